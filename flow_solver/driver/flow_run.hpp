// The rotor march of rotor-flow (hover, cyclic, forward flight), as a library so that the driver and
// the benchmarks run the same code.
//   hover: rotor speed (BEM inflow, cyclic) ramped up over numerics.spin_up_deg, AF time steps of
//     numerics.azimuth_step_deg until the thrust settles, at the earliest a quarter revolution after
//     the spin-up (its spread over the last numerics.hover_thrust_window_deg below hover_thrust_tolerance
//     times the thrust, or times the thrust at C_T = 1e-4 when that is larger), the step residual falls
//     below numerics.residual_tolerance, or numerics.hover_steps steps.
//   forward flight (advance_ratio > 0): the hover start, then numerics.forward_revolutions revolutions
//     with the free stream switched on impulsively; the rotor loads are N_b times the last revolution's
//     average of the one blade. From the second revolution on, its periodicity (the blade thrust against
//     the revolution before, azimuth by azimuth) is reported, and the march stops early once it is within
//     numerics.forward_periodicity_tolerance (when > 0). With operating.trim the march instead runs up to
//     trim.max_revolutions and stops once a revolution's loads are trimmed (rotor/flow/trim.hpp); after
//     every other revolution the controls move to the trim's next ones over kControlRampDeg of azimuth
//     (smoothstep; the collective through the grid motion, like the cyclic). revolutions.csv records
//     each revolution's controls and loads (revolution,theta0_deg,theta1c_deg,theta1s_deg,thrust_N,
//     flap_1c_Nm,flap_1s_Nm,torque_Nm,periodicity,trimmed: rotor thrust and torque, the blade's flap moment).
//   every step: the cyclic pitch and the elastic deformation (flow.elastic_motion, or the function given
//     to RotorRun::set_elastic_motion) move the blade grid to the step's end position (the grid
//     velocities follow from the positions); the blade elements take the deformation and its rate
//     (case_elastic_rate, or elastic_bdf2_rate for set_elastic_motion); the induced inflow
//     (flow_inflow.hpp) is advanced and applied before the solve, and the whole-blade loads (blade_loads.hpp:
//     CFD, blade elements inboard of the root plane) give thrust, torque and the inflow forcing after it.
// Files written while marching: residual.csv, history.csv (step,time_nd,azimuth_deg,mu,blade_thrust_N,
// blade_torque_Nm,residual_l2,subiterations, then fz_N_m at each history station), and with an inflow
// model inflow.csv (step,azimuth_deg,mu,ct,c1s,c1c,l0,l1s,l1c, then the lambda_i applied at each CFD
// blade station); with PRESCRIBED_WAKE also wake_inflow.csv, one block of rows per wake update
// (pass,azimuth_deg,cfd_ct,cfd_gamma_max,ct,gamma_max,k1,k2,Lambda,x,lambda_bem,lambda_total,
// lambda_near,lambda_partial per CFD station: the BEM inflow against the wake's total, own-near and
// partial inflow).
//   PRESCRIBED_WAKE hover: each time the march settles (at the earliest kMinWakePassDeg after the
//     last update) the wake is rebuilt from the CFD loads (under-relaxed) and the march goes on, until
//     the CFD's C_T and Gamma_max agree with those that drove the wake within kWakeTolerance, or after
//     flow.inflow.prescribed_wake.max_updates updates.
#pragma once

#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "blade_loads.hpp"
#include "flow_case.hpp"
#include "flow_inflow.hpp"
#include "flow_output.hpp"

namespace rotor::flow_driver {

struct Outcome {
  std::unique_ptr<flow::PotentialSolver> solver;
  flow::LoadOptions lo;
  flow::SolveStatus status = flow::SolveStatus::Ok;
  std::string stop_reason;
  int steps = 0;
  double residual = 0.0;
  BladeLoads blade;  ///< one blade: final state (hover) or last revolution's average (forward flight)
  /// Forward flight, per completed revolution: the one blade's mean loads and the periodicity
  /// max_psi |T(psi) - T(psi - 360 deg)| / max(max_psi |T|, T_floor) (NaN for the first revolution).
  struct Revolution {
    BladeLoads mean;
    double periodicity = NAN;
    flow::TrimControls controls;  ///< at the revolution's end (the trim's next change starts there)
    flow::TrimLoads loads;        ///< rotor thrust and the blade's flap-moment harmonics
    bool trimmed = false;         ///< within operating.trim's tolerances (false without trim)
  };
  std::vector<Revolution> revolutions;
  bool trimmed = false;  ///< operating.trim: the last revolution was trimmed
  /// Whole-blade loads of the final step (rotor modes); refers to the RotorSetup of the run.
  std::optional<WholeBladeLoads> whole_blade;
  /// PRESCRIBED_WAKE: every wake update of the hover, and whether the last pass changed C_T and
  /// Gamma_max by less than kWakeTolerance (the loop's fixed point).
  std::vector<WakeUpdate> wake;
  bool wake_settled = false;
  double wake_ct_change = NAN, wake_gamma_change = NAN;  ///< of the last pass, relative
  bool failed() const {
    return status == flow::SolveStatus::NonFinite || status == flow::SolveStatus::Diverged;
  }
};

flow::LoadOptions rotor_load_options(const RotorSetup& r);

/// Blade azimuth [rad] at time t (nd) from the start: the integral of the rotor speed over the cosine
/// spin-up ramp (half its duration's worth of azimuth is lost to it), Omega t without a ramp.
double blade_azimuth(const RotorSetup& r, double t);

/// The blade's elastic deformation at azimuth psi [rad] in the grid motion's units (stations in chords,
/// flow::ElasticStation), for the end of the coming step.
using ElasticMotionFn = std::function<std::vector<flow::ElasticStation>(double psi)>;

/// The case's flow.elastic_motion at azimuth psi [rad]: steady + cos psi + sin psi parts (chords, rad).
std::vector<flow::ElasticStation> case_elastic_motion(const RotorSetup& r, double psi);
/// Its rate d/dt = psi_rate d/dpsi, psi_rate [rad per nd time] (Omega c / a_inf at full speed): every
/// field per unit nd time, at the case's stations.
std::vector<flow::ElasticStation> case_elastic_rate(const RotorSetup& r, double psi, double psi_rate);
/// The rate of a deformation known step by step: (now - before) / dt per field, at now's stations, with
/// before interpolated there (interpolate_elastic); before empty: the undeformed blade.
std::vector<flow::ElasticStation> elastic_difference_rate(const std::vector<flow::ElasticStation>& now,
                                                          const std::vector<flow::ElasticStation>& before,
                                                          double dt);
/// The same rate as the BDF2 step takes its grid velocity (PotentialSolver::set_grid_positions):
/// (3 now - 4 before + before2) / (2 dt), before2 the deformation a step before `before`.
std::vector<flow::ElasticStation> elastic_bdf2_rate(const std::vector<flow::ElasticStation>& now,
                                                    const std::vector<flow::ElasticStation>& before,
                                                    const std::vector<flow::ElasticStation>& before2,
                                                    double dt);

/// The march in its two parts (the benchmarks time them apart).
class RotorRun {
 public:
  /// Builds the blade grid and the solver at rest; opens the run files in out.
  RotorRun(const RotorSetup& r, const std::filesystem::path& out);
  ~RotorRun();
  /// Replaces the case's flow.elastic_motion: f gives the deformation for each coming step (a structural
  /// solution, say); the grid follows it through the moving-grid machinery, and the blade elements take
  /// it with its step difference as the rate (elastic_bdf2_rate under BDF2, as the grid velocity).
  void set_elastic_motion(ElasticMotionFn f);
  /// Coupled trim: the pitch controls move from those at azimuth psi_from [rad] to c at psi_to (the
  /// coordinator's commanded controls at the end of the coupling step), in place of the case's.
  void command_controls(const flow::TrimControls& c, double psi_from, double psi_to);
  /// The hover run (or the hover start of a forward-flight case) until it settles or the step budget.
  void hover(const std::atomic<bool>& stop);
  /// The forward-flight revolutions from the hover state (nothing after a failed or stopped hover).
  void forward(const std::atomic<bool>& stop);
  const Outcome& outcome() const;
  Outcome finish();  ///< the outcome, moved out (the run is done)

  // Coupled marching (rotor-flow-node), after hover() and, in forward flight, forward():
  /// The time steps at full speed and the case's advance ratio up to nd time t_end (the last one ends
  /// within half a step of it), the deformation from set_elastic_motion. False when the solver failed
  /// (outcome().status, stop_reason) or the march was stopped.
  bool advance_to(double t_end, const std::atomic<bool>& stop);
  /// Blade azimuth [rad] of the present state, counted from the start (blade_azimuth).
  double azimuth() const;
  /// The whole-blade loads of the last step at spans r [m] (blade_loads.hpp: per unit span, hub axes,
  /// moment about the quarter chord). @throws std::logic_error before the first step.
  std::vector<SpanLoad> loads_at(std::span<const double> r) const;
  /// What a coupling step changes: the solver state, the deformation last applied (the next step's
  /// rate is taken from it), and the march's loads record and induced-inflow state (DREES, PITT_PETERS;
  /// the other models are fixed once the hover start is done).
  struct CouplingState {
    flow::SolverState solver;
    std::vector<flow::ElasticStation> applied, applied_previous;  ///< last and the one before
    std::vector<double> march;  ///< loads record, last step's loads, inflow model state
    /// The pitch controls' schedule (command_controls): a trimmed run's controls, ramping or steady.
    std::vector<double> controls;
    int steps = 0;
    /// Sizes of this run's residual.csv, history.csv, inflow.csv: a restore cuts them back, so a repeated
    /// step leaves its last repeat's rows only. Empty (a state read from a checkpoint): files left alone.
    std::vector<long long> log_sizes;
  };
  CouplingState coupling_state() const;
  /// Back to a saved coupling state: the following steps repeat those after it to the bit.
  void restore(const CouplingState& c);

 private:
  struct State;
  const RotorSetup& r_;
  std::unique_ptr<State> s_;
};

/// Hover start, then the forward-flight revolutions when r.advance_ratio > 0; files into out.
/// @pre r outlives the returned Outcome (its whole_blade loads read the setup).
Outcome run_rotor(const RotorSetup& r, const std::filesystem::path& out, const std::atomic<bool>& stop);

}  // namespace rotor::flow_driver
