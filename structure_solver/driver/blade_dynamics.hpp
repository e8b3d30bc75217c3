// Blade response to sectional loads: Newmark on the rotating beam linearised about its centrifugal
// equilibrium, with Rayleigh damping fitted to two modes at the operating rotor speed. Shared by
// rotor-beam (prescribed loads) and the structure participant (loads from the flow), so both give the
// same numbers for the same loads.
#pragma once

#include <memory>
#include <string>

#include "rotor/structure/beam_model.hpp"
#include "rotor/structure/damping.hpp"
#include "rotor/structure/equilibrium.hpp"
#include "rotor/structure/loads.hpp"
#include "rotor/structure/modal.hpp"
#include "rotor/structure/newmark.hpp"

namespace rotor::structure_driver {

struct DampingTarget {
  structure::ModeKind kind = structure::ModeKind::kFlap;
  int index = 1;
  double ratio = 0.01;
};

/// "flap1", "lag2", "torsion1", "axial1" -> (kind, index); throws std::invalid_argument otherwise.
DampingTarget parse_mode_name(const std::string& name, double ratio);

struct DynamicsSettings {
  double dt = 0;  ///< [s]
  DampingTarget damping_1{structure::ModeKind::kFlap, 1, 0.01};
  DampingTarget damping_2{structure::ModeKind::kTorsion, 1, 0.01};
  structure::NewmarkParameters newmark;
};

class BladeDynamics {
 public:
  /// Solves the equilibrium, fits the damping, factorises Newmark. Check status() before use.
  BladeDynamics(structure::BladeDefinition blade, structure::PhysicsOptions physics, DynamicsSettings settings);

  structure::Status status() const { return status_; }
  const std::string& message() const { return message_; }
  const structure::BeamModel& model() const { return *model_; }
  const structure::EquilibriumResult& equilibrium() const { return equilibrium_; }
  const structure::RayleighCoefficients& damping() const { return damping_; }

  /// State at t0: at rest on the static deflection under the loads at t0 (no start-up transient).
  structure::NewmarkState initial_state(const structure::SectionalLoads& loads, double t0) const;
  /// Advances the state by dt to the loads at its end.
  structure::Status step(structure::NewmarkState& s, const structure::SectionalLoads& loads_next) const;
  /// Total motion at the nodes (equilibrium plus dynamic part), hub frame.
  structure::NodeMotion motion(const structure::NewmarkState& s) const;

 private:
  Eigen::VectorXd reduced_load(const structure::SectionalLoads& loads) const;

  std::unique_ptr<structure::BeamModel> model_;
  structure::EquilibriumResult equilibrium_;
  structure::StructuralMatrices matrices_;
  structure::RayleighCoefficients damping_;
  std::unique_ptr<structure::Newmark> newmark_;
  structure::Status status_ = structure::Status::kSuccess;
  std::string message_;
};

}  // namespace rotor::structure_driver
