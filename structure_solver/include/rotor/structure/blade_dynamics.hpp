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
//
// Commanded pitch (a trimmed coupled run): set_pitch before a step turns the whole blade about its pitch
// axis to the commanded pitch at the step's end, as the pitch bearing inboard of the clamp does. The
// blade is then linearised about its equilibrium at that pitch (section axes, propeller moment,
// flap-lag coupling of the pitched principal axes) while its displacement and velocity carry on: the
// unknowns stay the displacement from the first equilibrium, q = q_eq(0) + p, and each step solves
//   M p'' + C(theta) p' + K(theta) (p - (q_eq(theta) - q_eq(0))) = P_aero + P_feathering,
// with the rigid feathering motion's inertia P_feathering: per unit span a force -m d theta'' along the
// section normal (d the centre of mass ahead of the pitch axis) and a moment about the elastic axis
// -(I_cg + m d (d - e)) theta'' along the pitch axis (e the elastic axis ahead of it). Left out: the
// feathering rate's Coriolis and centrifugal cross terms (theta' Omega), of the order of theta' / Omega
// against one.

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

/// The blade's rigid pitch about its pitch axis at a step's end (set_pitch).
struct PitchMotion {
  double theta = 0.0;         ///< pitch [rad], nose up; replaces the definition's collective
  double acceleration = 0.0;  ///< theta'' [rad/s^2]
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

  // Rest at the static linear solution under `loads` (the Newmark state's load is set to them); after
  // set_pitch, at that pitch with its feathering inertia.
  Status start_from_static(const SectionalLoads& loads);

  // @pre status() == kSuccess. @post time advanced by dt; on failure the state is unchanged.
  Status step(const SectionalLoads& loads_next);
  Status step_nodal(const Eigen::VectorXd& loads_next_full);

  NodeMotion motion() const;
  std::vector<BladePoint> deflection(const std::vector<double>& radii) const;  // total, Hermite/linear

  const NewmarkState& state() const { return state_; }
  void restore(const NewmarkState& s);

  /// The pitch of the next step (see the file comment): the model, equilibrium and Newmark operator at
  /// p.theta (rebuilt when it changes; the same pitch gives the same operator, whatever came before, so
  /// a restored state repeats its steps to the bit). Every later step solves in the form above; a blade
  /// never given a pitch keeps the definition's collective and the incremental steps. The damping keeps
  /// its Rayleigh coefficients. Failure (equilibrium or factorisation at that pitch) leaves the blade as
  /// it was and is returned with message().
  /// @throws std::invalid_argument for a pitch or acceleration that is not finite, or a pitch beyond
  /// +-90 deg.
  Status set_pitch(const PitchMotion& p);
  /// The pitch of the present operator [rad].
  double pitch() const { return model_.definition().collective; }

 private:
  Status fail(Status s, std::string why);
  /// Consistent nodal loads of the feathering inertia (full vector) at acceleration theta''.
  Eigen::VectorXd feathering_loads(double acceleration) const;

  BeamModel model_;
  DynamicsOptions options_;
  Status status_ = Status::kSuccess;
  std::string message_;
  Eigen::VectorXd q_eq_;
  StructuralMatrices mats_;
  RayleighCoefficients damping_;
  std::unique_ptr<Newmark> newmark_;
  NewmarkState state_;
  // commanded pitch (set_pitch): the operator's damping matrix, the load K(theta) (q_eq(theta) - q_eq(0))
  // (reduced) and the feathering acceleration of the next step
  bool pitched_ = false;
  SparseMatrix damping_matrix_;
  Eigen::VectorXd pitch_offset_;
  double feathering_ = 0.0;
};

}  // namespace rotor::structure
