#pragma once
// The FE beam blade: mesh, reference geometry, root constraints and assembly of the operator
// M q'' + (C + G) q' + K q = F about a configuration q (style.md section 2: physics is an operator; time
// stepping lives in newmark.hpp).
//
// Vectors: "full" vectors have 6 * num_nodes() entries (dofs.hpp layout, hub frame); "reduced" vectors
// hold only the free DOF (root constraints removed). Matrices returned by assemble() are reduced.

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <utility>
#include <vector>

#include "rotor/structure/blade_definition.hpp"
#include "rotor/structure/dofs.hpp"
#include "rotor/structure/element.hpp"

namespace rotor::structure {

using SparseMatrix = Eigen::SparseMatrix<double>;

struct StructuralMatrices {
  SparseMatrix mass;        // M
  SparseMatrix stiffness;   // K = KE + KG + KC + moment stiffness (+ hinge springs), tangent about q
  SparseMatrix gyroscopic;  // G (skew), zero when PhysicsOptions::coriolis is off
};

class BeamModel {
 public:
  // Validates the definition (throws std::invalid_argument) and builds the mesh. With droop a node is
  // placed at the droop radius.
  explicit BeamModel(BladeDefinition definition, PhysicsOptions physics = {});

  const BladeDefinition& definition() const { return def_; }
  const PhysicsOptions& physics() const { return physics_; }
  double rotor_speed() const { return def_.rotor_speed; }

  int num_nodes() const { return static_cast<int>(span_.size()); }
  int num_elements() const { return num_nodes() - 1; }
  int num_dofs() const { return kDofsPerNode * num_nodes(); }
  int num_free_dofs() const { return num_free_; }

  // Spanwise coordinate of each node [m] (distance along the undeformed reference axis from the shaft).
  const std::vector<double>& node_span() const { return span_; }
  // Undeformed elastic-axis position of a node in the hub frame [m].
  const Eigen::Vector3d& reference_position(int node) const { return x0_[node]; }
  // Undeformed element frame (t, c, n).
  const Eigen::Matrix3d& reference_frame(int element) const { return frame0_[element]; }

  // Reduced index of a full DOF, or -1 if constrained.
  int free_index(int full_dof) const { return free_index_[full_dof]; }
  Eigen::VectorXd reduce(const Eigen::VectorXd& full) const;
  Eigen::VectorXd expand(const Eigen::VectorXd& reduced) const;

  // Tangent operator about the configuration q (full vector of total displacements from the undeformed
  // blade; q = 0 gives the classical linearisation about the undeformed blade). Element frames and the
  // tension follow the deformed geometry.
  StructuralMatrices assemble(const Eigen::VectorXd& q_full) const;

  // Nonlinear residual parts at configuration q (full vectors, hub frame): centrifugal generalised forces
  // and corotational elastic forces (including the root hinge springs).
  Eigen::VectorXd centrifugal_load(const Eigen::VectorXd& q_full) const;
  Eigen::VectorXd internal_force(const Eigen::VectorXd& q_full) const;

  // Element geometry (corotational frame, local deformation) at configuration q.
  ElementGeometry element_geometry(int element, const Eigen::VectorXd& q_full) const;
  // Centrifugal tension [N] at the Gauss points of each element for configuration q: the outboard
  // centrifugal force (on the c.g. points) projected on the element axis.
  std::vector<ElementSections> element_sections(const std::vector<ElementGeometry>& geometry) const;
  std::vector<ElementGeometry> all_geometry(const Eigen::VectorXd& q_full) const;
  // Tension [N] at a spanwise station for configuration q (piecewise from the Gauss points, for output).
  double tension(double span, const Eigen::VectorXd& q_full) const;

  const GaussRule& gauss() const { return rule_; }
  // Element containing a spanwise station (clamped to the blade) and the local coordinate xi in [0, 1].
  std::pair<int, double> locate(double span) const;

 private:
  Eigen::Vector3d element_force(const ElementGeometry& g, double xi_from) const;
  void build_mesh();
  void build_dof_map();

  BladeDefinition def_;
  PhysicsOptions physics_;
  GaussRule rule_;
  std::vector<double> span_;
  std::vector<Eigen::Vector3d> x0_;
  std::vector<Eigen::Matrix3d> frame0_;
  std::vector<double> pitch0_;  // frame pitch of each element [rad]
  std::vector<int> free_index_;
  std::vector<int> full_index_;
  int num_free_ = 0;
};

}  // namespace rotor::structure
