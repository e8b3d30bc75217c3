#include "rotor/structure/blade_dynamics.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "rotor/structure/equilibrium.hpp"
#include "rotor/structure/modal.hpp"

namespace rotor::structure {

BladeDynamics::BladeDynamics(BladeDefinition definition, PhysicsOptions physics, DynamicsOptions options)
    : model_(std::move(definition), physics), options_(options) {
  if (!(options_.dt > 0.0) || !std::isfinite(options_.dt)) {
    throw std::invalid_argument("DynamicsOptions: dt must be > 0 [s]");
  }
  if (!(options_.damping_ratio >= 0.0))
    throw std::invalid_argument("DynamicsOptions: damping_ratio must be >= 0");
  const int n = model_.num_free_dofs();
  state_ = {Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n),
            Eigen::VectorXd::Zero(n), 0.0};
  const EquilibriumResult eq = solve_equilibrium(model_);
  q_eq_ = eq.q;
  if (eq.status != Status::kSuccess) {
    fail(eq.status, "steady equilibrium: " + eq.message);
    return;
  }
  mats_ = model_.assemble(q_eq_);
  double w1 = options_.damping_omega1, w2 = options_.damping_omega2;
  if (std::isnan(w1) || std::isnan(w2)) {
    // Fit frequencies from the undamped modes (no Coriolis needed for a damping fit).
    PhysicsOptions plain = physics;
    plain.coriolis = false;
    const BeamModel symmetric(model_.definition(), plain);
    ModalOptions mo;
    mo.modes = std::min(12, n - 1);
    const ModalResult modes = modal_analysis(symmetric, q_eq_, mo);
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    const auto& m1 = options_.damping_mode_1;
    const auto& m2 = options_.damping_mode_2;
    if (std::isnan(w1)) w1 = kTwoPi * modes.frequency_hz(m1.kind, m1.index);
    if (std::isnan(w2)) w2 = kTwoPi * modes.frequency_hz(m2.kind, m2.index);
    if (modes.status != Status::kSuccess || !(w1 > 0.0) || !(w2 > 0.0)) {
      fail(Status::kNotConverged, std::string("damping fit: ") + to_string(m1.kind) + " " + std::to_string(m1.index) +
                                      " or " + to_string(m2.kind) + " " + std::to_string(m2.index) +
                                      " not found among the first 12 modes; choose other damping modes");
      return;
    }
  }
  const double ratio_2 = std::isnan(options_.damping_ratio_2) ? options_.damping_ratio : options_.damping_ratio_2;
  if (!(ratio_2 >= 0.0)) throw std::invalid_argument("DynamicsOptions: damping_ratio_2 must be >= 0");
  damping_ = rayleigh_from_modal(w1, options_.damping_ratio, w2, ratio_2);
  const SparseMatrix c = rayleigh_matrix(damping_, mats_.mass, mats_.stiffness) + mats_.gyroscopic;
  newmark_ = std::make_unique<Newmark>(mats_.mass, c, mats_.stiffness, options_.dt, options_.newmark);
  if (newmark_->status() != Status::kSuccess) fail(newmark_->status(), "Newmark effective stiffness");
}

Status BladeDynamics::fail(Status s, std::string why) {
  status_ = s;
  message_ = std::move(why);
  return s;
}

Status BladeDynamics::start_from_static(const SectionalLoads& loads) {
  if (status_ != Status::kSuccess) return status_;
  const Eigen::VectorXd p = model_.reduce(consistent_nodal_loads(model_, loads));
  Eigen::SimplicialLDLT<SparseMatrix> k(mats_.stiffness);
  if (k.info() != Eigen::Success) return Status::kSingular;
  const Eigen::VectorXd q = k.solve(p);
  state_ = newmark_->initial_state(q, Eigen::VectorXd::Zero(q.size()), p, state_.time);
  return Status::kSuccess;
}

Status BladeDynamics::step(const SectionalLoads& loads_next) {
  return step_nodal(consistent_nodal_loads(model_, loads_next));
}

Status BladeDynamics::step_nodal(const Eigen::VectorXd& loads_next_full) {
  if (status_ != Status::kSuccess) return status_;
  NewmarkState next = state_;
  const Status s = newmark_->step(next, model_.reduce(loads_next_full));
  if (s == Status::kSuccess) state_ = std::move(next);
  return s;
}

NodeMotion BladeDynamics::motion() const {
  return sample_node_motion(model_, q_eq_ + model_.expand(state_.q), model_.expand(state_.qdot));
}

std::vector<BladePoint> BladeDynamics::deflection(const std::vector<double>& radii) const {
  return evaluate_blade(model_, q_eq_ + model_.expand(state_.q), radii);
}

void BladeDynamics::restore(const NewmarkState& s) {
  if (s.q.size() != state_.q.size())
    throw std::invalid_argument("BladeDynamics::restore: state of another model");
  state_ = s;
}

}  // namespace rotor::structure
