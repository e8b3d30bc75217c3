#include "rotor/structure/equilibrium.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rotor::structure {

EquilibriumResult solve_equilibrium(const BeamModel& model, const Eigen::VectorXd& external_full,
                                    const EquilibriumOptions& options) {
  if (external_full.size() != 0 && external_full.size() != model.num_dofs()) {
    throw std::invalid_argument("solve_equilibrium: external load must be empty or have num_dofs() entries");
  }
  if (options.max_iterations < 1 || !(options.tolerance > 0.0)) {
    throw std::invalid_argument("EquilibriumOptions: max_iterations >= 1 and tolerance > 0 required");
  }
  const Eigen::VectorXd external =
      external_full.size() ? external_full : Eigen::VectorXd(Eigen::VectorXd::Zero(model.num_dofs()));
  EquilibriumResult out;
  out.q = Eigen::VectorXd::Zero(model.num_dofs());
  const double reference = model.reduce(model.centrifugal_load(out.q) + external).norm();
  if (reference == 0.0) {
    out.status = Status::kSuccess;
    return out;
  }
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  for (out.iterations = 0; out.iterations <= options.max_iterations; ++out.iterations) {
    const Eigen::VectorXd r =
        model.reduce(model.centrifugal_load(out.q) + external - model.internal_force(out.q));
    out.relative_residual = r.norm() / reference;
    if (!std::isfinite(out.relative_residual)) {
      out.status = Status::kDiverged;
      out.message = "non-finite residual at iteration " + std::to_string(out.iterations);
      return out;
    }
    if (out.relative_residual <= options.tolerance) {
      out.status = Status::kSuccess;
      return out;
    }
    if (out.iterations == options.max_iterations) break;
    solver.compute(model.assemble(out.q).stiffness);
    if (solver.info() != Eigen::Success) {
      out.status = Status::kSingular;
      out.message = "tangent stiffness factorisation failed at iteration " + std::to_string(out.iterations);
      return out;
    }
    // The rotation DOF hold total rotation vectors and the tangent works on spatial increments; adding
    // the increment is first-order consistent, which only affects the rate: the residual is exact in q.
    out.q += model.expand(solver.solve(r));
  }
  out.status = Status::kNotConverged;
  out.message = "relative residual " + std::to_string(out.relative_residual) + " after " +
                std::to_string(options.max_iterations) + " iterations";
  return out;
}

}  // namespace rotor::structure
