#pragma once
// Interface data: sectional loads -> consistent nodal forces, and nodal motion -> sampled blade motion.
//
// Stations are spanwise coordinates [m] along the undeformed reference axis from the shaft (the radius for
// a straight, unconed blade), as in the coupling messages (DESIGN.md section 3).

#include <Eigen/Dense>
#include <vector>

#include "rotor/structure/beam_model.hpp"

namespace rotor::structure {

// Sectional loads in the hub rotating frame at arbitrary increasing stations: force per unit span
// (fx, fy, fz) [N/m] and moment per unit span about the elastic axis (mx, my, mz) [N m/m]. Linear between
// stations, zero outside [radius.front(), radius.back()].
struct SectionalLoads {
  std::vector<double> radius;
  std::vector<Eigen::Vector3d> force;
  std::vector<Eigen::Vector3d> moment;

  // Throws std::invalid_argument naming the field.
  void validate() const;
};

// Consistent nodal loads (full vector, hub frame): integral of the element shape functions times the
// interpolated loads, exact Gauss quadrature on every piece between stations and element ends, using the
// element frames of configuration q_full (empty: undeformed).
Eigen::VectorXd consistent_nodal_loads(const BeamModel& model, const SectionalLoads& loads,
                                       const Eigen::VectorXd& q_full = {});

// Nodal motion for the coupling message: values at the nodes, hub frame.
struct NodeMotion {
  std::vector<double> radius;
  std::vector<Eigen::Vector3d> displacement, rotation, velocity, angular_velocity;
};
NodeMotion sample_node_motion(const BeamModel& model, const Eigen::VectorXd& q_full,
                              const Eigen::VectorXd& qdot_full);

// Blade motion at an arbitrary station: Hermite interpolation for bending, linear for axial and twist,
// in each element's reference frame (hub-frame results). Linear in q, so pass qdot for velocities.
struct BladePoint {
  double radius = 0.0;
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();  // (u, v, w) [m]
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();      // (theta_x, theta_y, theta_z) [rad]
  double flap_slope() const { return -rotation.y(); }      // w'
  double lag_slope() const { return rotation.z(); }        // v'
  double twist() const { return rotation.x(); }
};
std::vector<BladePoint> evaluate_blade(const BeamModel& model, const Eigen::VectorXd& q_full,
                                       const std::vector<double>& radii);

}  // namespace rotor::structure
