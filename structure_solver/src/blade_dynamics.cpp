#include "rotor/structure/blade_dynamics.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "rotation.hpp"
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
  damping_matrix_ = rayleigh_matrix(damping_, mats_.mass, mats_.stiffness) + mats_.gyroscopic;
  newmark_ =
      std::make_unique<Newmark>(mats_.mass, damping_matrix_, mats_.stiffness, options_.dt, options_.newmark);
  if (newmark_->status() != Status::kSuccess) fail(newmark_->status(), "Newmark effective stiffness");
}

Status BladeDynamics::set_pitch(const PitchMotion& p) {
  if (status_ != Status::kSuccess) return status_;
  if (!std::isfinite(p.theta) || !std::isfinite(p.acceleration) ||
      std::abs(p.theta) >= 0.5 * std::numbers::pi)
    throw std::invalid_argument("BladeDynamics::set_pitch: the pitch must be finite and within +-90 deg");
  if (!pitched_ || p.theta != pitch()) {
    BladeDefinition d = model_.definition();
    d.collective = p.theta;
    BeamModel model(std::move(d), model_.physics());
    const EquilibriumResult eq = solve_equilibrium(model);  // from the undeformed blade: history-free
    if (eq.status != Status::kSuccess) {
      message_ =
          "equilibrium at pitch " + std::to_string(p.theta * 180 / std::numbers::pi) + " deg: " + eq.message;
      return eq.status;
    }
    StructuralMatrices mats = model.assemble(eq.q);
    SparseMatrix c = rayleigh_matrix(damping_, mats.mass, mats.stiffness) + mats.gyroscopic;
    auto newmark = std::make_unique<Newmark>(mats.mass, c, mats.stiffness, options_.dt, options_.newmark);
    if (newmark->status() != Status::kSuccess) {
      message_ =
          "Newmark effective stiffness at pitch " + std::to_string(p.theta * 180 / std::numbers::pi) + " deg";
      return newmark->status();
    }
    pitch_offset_ = mats.stiffness * model.reduce(eq.q - q_eq_);
    model_ = std::move(model);
    mats_ = std::move(mats);
    damping_matrix_ = std::move(c);
    newmark_ = std::move(newmark);
  }
  pitched_ = true;
  feathering_ = p.acceleration;
  return Status::kSuccess;
}

Eigen::VectorXd BladeDynamics::feathering_loads(double acceleration) const {
  const BladeDefinition& d = model_.definition();
  const Eigen::Matrix3d cone = detail::rot_y(-d.precone);
  const Eigen::Vector3d axis = cone.col(0);
  SectionalLoads l;
  const double e = model_.node_span().front(), tip = model_.node_span().back();
  for (int i = 0; i <= 2 * model_.num_elements(); ++i) {
    const double s = e + (tip - e) * i / (2.0 * model_.num_elements());
    const SectionProperties& sp = d.sections.at(s);
    const Eigen::Matrix3d frame = cone * detail::rot_x(d.collective + sp.pretwist);
    const Eigen::Vector3d normal =
        frame.col(2);  // where a point ahead of the pitch axis moves as theta grows
    l.radius.push_back(s);
    l.force.push_back(-sp.mass * sp.cg_offset * acceleration * normal);
    const double inertia = sp.polar_inertia() + sp.mass * sp.cg_offset * (sp.cg_offset - sp.ea_offset);
    l.moment.push_back(-inertia * acceleration * axis);
  }
  return consistent_nodal_loads(model_, l);
}

Status BladeDynamics::fail(Status s, std::string why) {
  status_ = s;
  message_ = std::move(why);
  return s;
}

Status BladeDynamics::start_from_static(const SectionalLoads& loads) {
  if (status_ != Status::kSuccess) return status_;
  Eigen::VectorXd p = model_.reduce(consistent_nodal_loads(model_, loads));
  if (pitched_) p += pitch_offset_ + model_.reduce(feathering_loads(feathering_));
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
  Eigen::VectorXd p = model_.reduce(loads_next_full);
  if (pitched_) {
    // The state's load as the present operator sees the state: the incremental step is then the
    // equation of motion at the step's end with this operator, whatever operator the state was made by.
    next.load = mats_.mass * next.qddot + damping_matrix_ * next.qdot + mats_.stiffness * next.q;
    p += pitch_offset_;
    if (feathering_ != 0.0) p += model_.reduce(feathering_loads(feathering_));
  }
  const Status s = newmark_->step(next, p);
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
