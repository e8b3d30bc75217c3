#pragma once
// The two-node, 12-DOF rotating beam element (structure-physics.md section 1.3).
//
// Local element frame: columns of `frame` are (t, c, n) in hub coordinates: t along the element axis
// (node a -> node b), c the section chord direction toward the leading edge at the element's mean pitch,
// n = t x c. Local DOF per node use the same order as the global ones (dofs.hpp) in (t, c, n) axes;
// global = G^T local with G = blockdiag(R^T, R^T, R^T, R^T) and R = frame. Interpolation on xi in [0, 1]:
// u and twist linear, v and w Hermite cubic with v' = theta_z, w' = -theta_y (local axes).
//
// Terms (all integrated by Gauss quadrature over the element):
//   M   consistent mass of the c.g. point (offset e_g along the local chord) + polar inertia about it;
//   KE  EA u'^2 + [v'' w''] EI(pitch) [v'' w'']^T + GJ phi'^2, EI tensor rotated by the local twist;
//   KG  T (v'^2 + w'^2 + k_A^2 phi'^2), T the centrifugal tension at the Gauss point;
//   KC  Hessian of the centrifugal potential -1/2 m Omega^2 |P X_cg|^2, P = diag(1, 1, 0) in HUB axes: the
//       in-plane softening -m Omega^2 on the hub x and y translations only (so it stays on the in-plane
//       coordinate at any pitch, precone or droop), the e_g couplings of Hodges-Dowell, and the torsional
//       propeller-moment stiffness m Omega^2 (km2^2 - km1^2) cos 2theta (or the seed's K_GT);
//   G   Coriolis, 2 m Omega [z]x on the hub velocity of the c.g. point: skew (lag-axial, and flap-lag when
//       coned or deflected).

#include <Eigen/Dense>
#include <array>

#include "rotor/structure/section_properties.hpp"

namespace rotor::structure {

using Matrix12 = Eigen::Matrix<double, 12, 12>;
using Vector12 = Eigen::Matrix<double, 12, 1>;

enum class TorsionCentrifugalTerm {
  kPropellerMoment,  // m Omega^2 (km2^2 - km1^2) cos 2theta, with the steady moment at pitch (correct)
  kSeedKGT,          // the seed's K_GT = (Omega^2 l / 6) rho J [[2, 1], [1, 2]], rho J = I_p, no pitch effect
  kNone,
};

// Physics switches. Defaults are the correct model; the switches exist to reproduce known errors.
struct PhysicsOptions {
  bool inplane_softening = true;  // false reproduces the seed's lag error (~20 % high at 1000 rpm)
  bool coriolis = true;           // gyroscopic matrix in modal analysis and in the Newmark damping operator
  TorsionCentrifugalTerm torsion_term = TorsionCentrifugalTerm::kPropellerMoment;
  int gauss_points = 5;  // per element, 2..6; T is quadratic for uniform mass
};

// Hermite / linear interpolation rows at xi for an element of length l [m]; derivatives are d/dx.
struct ShapeRows {
  Eigen::Matrix<double, 1, 12> u, v, w, phi;      // values
  Eigen::Matrix<double, 1, 12> du, dv, dw, dphi;  // first derivatives
  Eigen::Matrix<double, 1, 12> ddv, ddw;          // second derivatives
  // Point kinematics: rows (u, v, w, theta_x, theta_y, theta_z) = (u, v, w, phi, -w', v').
  Eigen::Matrix<double, 6, 12> point() const;
};
ShapeRows shape_rows(double xi, double l);

// Gauss-Legendre nodes and weights on [0, 1], n = 1..6.
struct GaussRule {
  std::array<double, 6> xi{}, weight{};
  int n = 0;
};
GaussRule gauss_rule(int n);

// Everything the element integrals need about one element in its current configuration.
struct ElementGeometry {
  Eigen::Matrix3d frame;           // (t, c, n) columns, hub axes
  Eigen::Vector3d node_a, node_b;  // current elastic-axis positions [m]
  double length = 0.0;             // reference length [m] (shape functions use it)
  double span_a = 0.0;             // spanwise coordinate of node a [m]
  Vector12 local_deformation;      // corotational local DOF (zero in the reference configuration)
  double pitch_mid = 0.0;          // section pitch used in `frame` [rad]
};

// Sections at the Gauss points, with the twist of each section relative to the element frame.
struct ElementSections {
  std::array<SectionProperties, 6> props;
  std::array<double, 6> twist_rel{};  // section pitch minus frame pitch (pretwist variation) [rad]
  std::array<double, 6> tension{};    // centrifugal tension T [N]
};

struct ElementMatrices {
  Matrix12 mass, stiffness, gyroscopic;  // hub (global) axes
};

// Element matrices in hub axes. Omega in rad/s.
ElementMatrices element_matrices(const ElementGeometry& g, const ElementSections& s, const GaussRule& rule,
                                 double omega, const PhysicsOptions& physics);

// Generalised forces of the centrifugal field (c.g. point forces and the propeller moment) in hub axes.
Vector12 element_centrifugal_load(const ElementGeometry& g, const ElementSections& s, const GaussRule& rule,
                                  double omega, const PhysicsOptions& physics);

// Corotational internal force: G^T (KE + KG) d_local, hub axes.
Vector12 element_internal_force(const ElementGeometry& g, const ElementSections& s, const GaussRule& rule);

// Geometric stiffness of the element's end shears and moments turning with the corotational frame,
// -[F_k]x W per 3-vector block (W: frame rotation from nodal DOF), symmetrised. The axial force is left
// out: its (string) part is already in KG through the Hermite tension term. Zero about the undeformed
// blade; it carries the steady bending moment into the tangent (precone, droop, steady loads).
Matrix12 element_moment_stiffness(const ElementGeometry& g, const ElementSections& s, const GaussRule& rule);

// 12x12 transformation G (local = G * global).
Matrix12 element_rotation(const Eigen::Matrix3d& frame);

}  // namespace rotor::structure
