#pragma once
// Steady equilibrium of the rotating blade under centrifugal and steady external loads.
//
// Newton iteration on r(q) = F_centrifugal(q) + F_external - f_internal(q) = 0 with the element frames
// following the deformed geometry (corotational internal forces, centrifugal forces at the deformed c.g.
// positions, tension from the deformed geometry) and the tangent K(q) of BeamModel::assemble, which
// includes the geometric stiffness of the steady shears and moments (symmetrised). The tangent leaves out
// terms of the order of the axial strain T/EA and the dependence of the tension on the geometry, so
// convergence is fast-linear (a few iterations) rather than quadratic.

#include <Eigen/Dense>
#include <string>

#include "rotor/structure/beam_model.hpp"

namespace rotor::structure {

struct EquilibriumOptions {
  int max_iterations = 50;
  double tolerance = 1e-10;  // on ||r|| / ||F_centrifugal(0) + F_external|| (reduced DOF)
};

struct EquilibriumResult {
  Status status = Status::kNotConverged;
  int iterations = 0;
  double relative_residual = 0.0;
  Eigen::VectorXd q;  // full vector of total displacements (hub frame)
  std::string message;
};

// external_full: steady nodal loads (full vector, e.g. from consistent_nodal_loads); empty for none.
EquilibriumResult solve_equilibrium(const BeamModel& model, const Eigen::VectorXd& external_full = {},
                                    const EquilibriumOptions& options = {});

}  // namespace rotor::structure
