#include "blade_dynamics.hpp"

#include <Eigen/SparseLU>
#include <cmath>
#include <stdexcept>

namespace rotor::structure_driver {

using structure::ModeKind;
using structure::Status;

DampingTarget parse_mode_name(const std::string& name, double ratio) {
  static const std::pair<const char*, ModeKind> kinds[] = {
      {"flap", ModeKind::kFlap}, {"lag", ModeKind::kLag}, {"torsion", ModeKind::kTorsion}, {"axial", ModeKind::kAxial}};
  for (const auto& [prefix, kind] : kinds) {
    const std::string p = prefix;
    if (name.rfind(p, 0) == 0 && name.size() > p.size()) {
      const int index = std::atoi(name.c_str() + p.size());
      if (index >= 1) return {kind, index, ratio};
    }
  }
  throw std::invalid_argument("structure.damping mode '" + name + "': use a kind and a number, e.g. flap1 or torsion1");
}

BladeDynamics::BladeDynamics(structure::BladeDefinition blade, structure::PhysicsOptions physics,
                             DynamicsSettings settings) {
  model_ = std::make_unique<structure::BeamModel>(std::move(blade), physics);
  equilibrium_ = structure::solve_equilibrium(*model_);
  if (equilibrium_.status != Status::kSuccess) {
    status_ = equilibrium_.status;
    message_ = "steady equilibrium: " + equilibrium_.message;
    return;
  }
  matrices_ = model_->assemble(equilibrium_.q);
  // Damping is fitted on the classical (non-gyroscopic) modes, as measured damping ratios are quoted.
  structure::PhysicsOptions no_coriolis = physics;
  no_coriolis.coriolis = false;
  structure::BeamModel plain(model_->definition(), no_coriolis);
  structure::ModalOptions mo;
  mo.modes = 12;
  const auto modes = structure::modal_analysis(plain, equilibrium_.q, mo);
  const double f1 = modes.frequency_hz(settings.damping_1.kind, settings.damping_1.index);
  const double f2 = modes.frequency_hz(settings.damping_2.kind, settings.damping_2.index);
  if (modes.status != Status::kSuccess || !std::isfinite(f1) || !std::isfinite(f2)) {
    status_ = modes.status == Status::kSuccess ? Status::kNotConverged : modes.status;
    message_ = "modal analysis for the damping fit did not find both damping modes; " + modes.message;
    return;
  }
  damping_ = structure::rayleigh_from_modal(2 * M_PI * f1, settings.damping_1.ratio, 2 * M_PI * f2,
                                            settings.damping_2.ratio);
  Eigen::SparseMatrix<double> c = structure::rayleigh_matrix(damping_, matrices_.mass, matrices_.stiffness);
  c += matrices_.gyroscopic;  // zero without Coriolis
  newmark_ = std::make_unique<structure::Newmark>(matrices_.mass, c, matrices_.stiffness, settings.dt, settings.newmark);
  status_ = newmark_->status();
  if (status_ != Status::kSuccess) message_ = "Newmark effective stiffness could not be factorised";
}

Eigen::VectorXd BladeDynamics::reduced_load(const structure::SectionalLoads& loads) const {
  return model_->reduce(structure::consistent_nodal_loads(*model_, loads, equilibrium_.q));
}

structure::NewmarkState BladeDynamics::initial_state(const structure::SectionalLoads& loads, double t0) const {
  const Eigen::VectorXd p = reduced_load(loads);
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(matrices_.stiffness);
  Eigen::VectorXd q0 = lu.solve(p);
  if (lu.info() != Eigen::Success || !q0.allFinite()) q0.setZero(p.size());
  return newmark_->initial_state(q0, Eigen::VectorXd::Zero(p.size()), p, t0);
}

Status BladeDynamics::step(structure::NewmarkState& s, const structure::SectionalLoads& loads_next) const {
  return newmark_->step(s, reduced_load(loads_next));
}

structure::NodeMotion BladeDynamics::motion(const structure::NewmarkState& s) const {
  return structure::sample_node_motion(*model_, equilibrium_.q + model_->expand(s.q), model_->expand(s.qdot));
}

}  // namespace rotor::structure_driver
