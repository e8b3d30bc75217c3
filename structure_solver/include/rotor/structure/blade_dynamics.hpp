#pragma once
// The blade as the structure participant uses it: steady equilibrium under the centrifugal field,
// Rayleigh damping fitted on the equilibrium modes, and Newmark steps of the perturbation about it.
//
// Call sequence (one rotor speed):
//   BladeDynamics blade(definition, physics, options);   // equilibrium, modes, damping, factorisation
//   if (blade.status() != Status::kSuccess) report(blade.message());
//   blade.start_from_static(initial_loads);               // optional: begin at rest under the first loads
//   loop: saved = blade.state(); blade.step(loads_at_t_plus_dt); publish(blade.motion());
//         (implicit coupling: blade.restore(saved) and step again with the new loads)
// Loads are the aerodynamic (non-centrifugal) sectional loads in the hub rotating frame; the centrifugal
// field is in the equilibrium. motion() is total: equilibrium plus dynamic perturbation.

#include <Eigen/Dense>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "rotor/structure/beam_model.hpp"
#include "rotor/structure/damping.hpp"
#include "rotor/structure/loads.hpp"
#include "rotor/structure/modal.hpp"
#include "rotor/structure/newmark.hpp"

namespace rotor::structure {

// A mode by kind and number within its kind, e.g. {kTorsion, 1} for the first torsion mode.
struct ModeId {
  ModeKind kind = ModeKind::kFlap;
  int index = 1;
};

struct DynamicsOptions {
  double dt = 0.0;              // time step [s], > 0
  double damping_ratio = 0.01;  // modal damping ratio at the first fit frequency
  double damping_ratio_2 = std::numeric_limits<double>::quiet_NaN();  // at the second; NaN: damping_ratio
  // Fit frequencies [rad/s]; NaN: those of damping_mode_1/2 about the equilibrium (model_rotor.md:
  // first flap and first torsion).
  double damping_omega1 = std::numeric_limits<double>::quiet_NaN();
  double damping_omega2 = std::numeric_limits<double>::quiet_NaN();
  ModeId damping_mode_1{ModeKind::kFlap, 1};
  ModeId damping_mode_2{ModeKind::kTorsion, 1};
  NewmarkParameters newmark;
};

class BladeDynamics {
 public:
  // Throws std::invalid_argument on invalid definition or options; numerical failure (equilibrium, modes,
  // factorisation) is reported by status() and message().
  BladeDynamics(BladeDefinition definition, PhysicsOptions physics, DynamicsOptions options);

  Status status() const { return status_; }
  const std::string& message() const { return message_; }
  const BeamModel& model() const { return model_; }
  const Eigen::VectorXd& equilibrium() const { return q_eq_; }  // full vector
  const RayleighCoefficients& damping() const { return damping_; }
  const StructuralMatrices& matrices() const { return mats_; }
  double time() const { return state_.time; }

  // Rest at the static linear solution under `loads` (the Newmark state's load is set to them).
  Status start_from_static(const SectionalLoads& loads);

  // @pre status() == kSuccess. @post time advanced by dt; on failure the state is unchanged.
  Status step(const SectionalLoads& loads_next);
  Status step_nodal(const Eigen::VectorXd& loads_next_full);

  NodeMotion motion() const;
  std::vector<BladePoint> deflection(const std::vector<double>& radii) const;  // total, Hermite/linear

  const NewmarkState& state() const { return state_; }
  void restore(const NewmarkState& s);

 private:
  Status fail(Status s, std::string why);

  BeamModel model_;
  DynamicsOptions options_;
  Status status_ = Status::kSuccess;
  std::string message_;
  Eigen::VectorXd q_eq_;
  StructuralMatrices mats_;
  RayleighCoefficients damping_;
  std::unique_ptr<Newmark> newmark_;
  NewmarkState state_;
};

}  // namespace rotor::structure
