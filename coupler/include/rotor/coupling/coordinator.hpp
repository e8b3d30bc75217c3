// The coordinator: sequences the azimuth steps of a coupled run over a Transport, relaxes and checks the
// interface convergence, checks periodicity between revolutions, checkpoints, and stops the run with a
// message naming who failed, where and why (DESIGN.md §4).
//
// One step n -> n+1 (serial staggered): the flow solves at the interface motion x and publishes loads;
// the structure integrates the step with those loads and publishes x~. The explicit scheme accepts x~.
// The implicit scheme repeats the step (iteration k > 0) with x relaxed toward x~ until converged.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "rotor/coupling/acceleration.hpp"
#include "rotor/coupling/transport.hpp"

namespace rotor::coupling {

/// What one trim update decides (TrimLaw::update).
struct TrimUpdate {
  bool trimmed = false;  ///< within the trim's tolerances: the controls stay
  PitchControls next;    ///< otherwise the controls to move to
  std::string report;    ///< one line for the run log: the measured loads against the targets
};

/// One whole revolution of the blade's trim loads at steady controls: the blade azimuth at the end of
/// each step [rad] and the blade's thrust int fz dr [N] and flap moment about the hub int r fz dr [N m]
/// there.
struct TrimRevolution {
  std::vector<double> psi, thrust, flap_moment;
  std::size_t size() const { return psi.size(); }
  void clear() { psi.clear(), thrust.clear(), flap_moment.clear(); }
};

/// The trim of a coupled run (operating.trim): once per revolution, from the blade's loads at every step
/// of it, the controls to move to next. Implemented outside the coupler (the moment trim of
/// rotor/flow/trim.hpp), so the coordinator keeps no aerodynamic model of its own.
class TrimLaw {
 public:
  virtual ~TrimLaw() = default;
  /// One revolution at the present controls, once it repeats the one before (repeats()).
  virtual TrimUpdate update(const TrimRevolution& r) = 0;
  /// Whether `now` repeats `before` closely enough to be judged: the blade's response to the last
  /// change of the controls has settled as far as the trim can tell.
  [[nodiscard]] virtual bool repeats(const TrimRevolution& before, const TrimRevolution& now) const = 0;
  /// The law's own state as numbers for the coordinator's checkpoint, and back: a restarted run's law
  /// goes on as the uninterrupted run's would.
  [[nodiscard]] virtual std::vector<double> save() const = 0;
  /// @throws std::invalid_argument when `state` is not one of this law's (another case's checkpoint).
  virtual void restore(const std::vector<double>& state) = 0;
};

/// Where a trimmed run's trim stands at a checkpoint (CoordinatorState).
struct TrimState {
  PitchControls from, to;  ///< the commanded controls ramp from -> to ...
  double psi_change = 0;   ///< ... from this rotor azimuth [rad] since the run's start
  bool trimmed = false;
  int waited = 0;  ///< steady revolutions judged since the last change
  /// The steady revolution being recorded and the one before it (the settling check; empty after a
  /// change).
  TrimRevolution recording, before;
  std::vector<double> law;  ///< TrimLaw::save()
};

/// The coordinator's own part of a checkpoint: with it a restarted run judges periodicity and trims
/// exactly as the uninterrupted run.
struct CoordinatorState {
  /// The periodicity check's last complete revolution (empty before the first).
  std::vector<std::vector<double>> last_revolution;
  std::optional<TrimState> trim;  ///< a trimmed run's
};

struct CouplingSettings {
  enum class Scheme { kExplicit, kImplicit };
  enum class Relaxation { kConstant, kAitken };

  std::string flow_name = "flow";
  std::string structure_name = "structure";
  Scheme scheme = Scheme::kExplicit;
  Relaxation relaxation = Relaxation::kAitken;
  double relaxation_factor = 0.5;
  int min_iterations = 1;
  int max_iterations = 20;
  ConvergenceMeasure convergence;
  double omega_rad_s = 0;       ///< rotor speed
  double dt_s = 0;              ///< coupling time step
  std::int64_t total_steps = 0;
  int steps_per_revolution = 0;
  double periodicity_tolerance = 0;  ///< 0: run all steps
  int checkpoint_revolutions = 0;    ///< 0: never
  /// Azimuth [rad] over which the relayed data ramp in from zero at the start (start_ramp); 0: none.
  double start_ramp_rad = 0;
  /// > 0: a restarted run. Every participant restores its checkpoint of this step (a revolution boundary
  /// of the interrupted run), the structure answering with the motion it holds, and the run goes on
  /// from there.
  std::int64_t restart_step = 0;
  /// The coordinator's checkpoint of the restart step (on_checkpoint). Without a last revolution the
  /// restarted run's first revolution is not compared with the one before it; a trimmed run refuses a
  /// restart without its trim state.
  CoordinatorState restart_state;
  /// Trim (operating.trim); null: every participant keeps the case's controls. The commanded controls
  /// start at start_controls and move to each update's over control_ramp_rad of azimuth (smoothstep);
  /// each update judges a whole revolution at steady controls (after the start ramp, after the last
  /// change's ramp), and the run stops early for periodicity only once trimmed.
  std::shared_ptr<TrimLaw> trim;
  PitchControls start_controls;
  double control_ramp_rad = 1.5707963267948966;
  /// A revolution is judged once it repeats the steady revolution before it (TrimLaw::repeats: an elastic
  /// blade's response to a change takes revolutions to settle), or after trim_max_wait revolutions at
  /// steady controls.
  int trim_max_wait = 6;
  Duration timeout = Duration(60000);  ///< for every answer of a participant
  std::string case_name;
  std::string case_pb;  ///< serialized rotor.config.Case sent to every participant
};

/// The start ramp's factor at rotor azimuth psi [rad] from the run's start: (1 - cos(pi psi / psi_ramp)) / 2
/// up to psi_ramp, then 1 (also 1 for psi_ramp <= 0). The coordinator scales the motion it relays to the flow
/// and the loads it relays to the structure at step n by the factor at that step's end, so that a coupled
/// run starts from the rigid blade and the unloaded structure without an impulse, whatever the participants.
double start_ramp(double psi, double psi_ramp);

/// One accepted step, for history output.
struct StepRecord {
  std::int64_t step = 0;  ///< the step that ended: the motion is at time (step + 1) dt
  double time_s = 0;
  double azimuth_deg = 0;
  int revolution = 0;
  int iterations = 0;
  double residual_rel = 0;
  bool converged = true;
  double periodicity = 0;  ///< NaN until two revolutions are done
  double ramp = 1;         ///< start_ramp factor applied to the relayed data of this step
  BladeMotion motion;      ///< the structure's output
  BladeLoads loads;        ///< the flow's output (before the start ramp)
  PitchControls controls;  ///< commanded at the step's end (a trimmed run)
  bool trimmed = false;    ///< the last trim update found the run trimmed
};

class CoordinatorObserver {
 public:
  virtual ~CoordinatorObserver() = default;
  virtual void on_iteration(const CouplingDiagnostics&) {}
  virtual void on_step(const StepRecord&) {}
  virtual void on_message(const std::string&) {}
  /// Every participant confirmed its checkpoint of step n: a restart may resume from n, given the
  /// coordinator's own state there (CouplingSettings::restart_state).
  virtual void on_checkpoint(std::int64_t /*step*/, const CoordinatorState& /*state*/) {}
};

struct RunOutcome {
  enum class Kind { kCompleted, kPeriodic, kFailed, kInterrupted };
  Kind kind = Kind::kCompleted;
  std::string message;
  std::string participant;  ///< who failed (kFailed)
  std::int64_t step = -1;   ///< where it failed, or the number of steps run
  int iteration = 0;
  bool ok() const { return kind == Kind::kCompleted || kind == Kind::kPeriodic; }
};

/// Subscriptions the coordinator endpoint needs.
Subscriptions coordinator_subscriptions();

/// Revolution-to-revolution change of tip response and loads (periodic steady state measure).
class PeriodicityMonitor {
 public:
  explicit PeriodicityMonitor(int steps_per_revolution);
  /// Adds one step's channels; returns the change over the last two revolutions at a revolution
  /// boundary, NaN otherwise.
  double add(const std::vector<double>& channels);
  /// The last complete revolution's channels, one row per step (empty before the first).
  const std::vector<std::vector<double>>& last_revolution() const { return previous_; }
  /// Goes on from a checkpoint at a revolution boundary: its last_revolution().
  /// @throws std::invalid_argument when the rows do not make one revolution.
  void resume(std::vector<std::vector<double>> last_revolution);

 private:
  int n_;
  std::vector<std::vector<double>> previous_, current_;
};

class Coordinator {
 public:
  Coordinator(Transport& transport, CouplingSettings settings, CoordinatorObserver* observer = nullptr);
  /// Runs to the end (or the periodic state, or a failure). `interrupt` (may be null) is polled; when it
  /// becomes true the run stops cleanly with kInterrupted.
  RunOutcome run(const std::atomic<bool>* interrupt = nullptr);

 private:
  struct Failure {
    RunOutcome outcome;
  };
  void connect();
  BladeMotion await_initial_motion();
  BladeMotion restore(std::int64_t n);
  std::pair<BladeMotion, BladeLoads> couple_step(std::int64_t n, const BladeMotion& start, StepRecord& rec);
  BladeLoads solve_flow(std::int64_t n, int k, const BladeMotion& x);
  BladeMotion solve_structure(std::int64_t n, int k, const BladeLoads& f);
  void checkpoint(std::int64_t n, const PeriodicityMonitor& periodicity);
  void command(const std::string& target, std::int64_t n, int k, Action a, const std::string& reason = {});
  void await_done(const std::string& name, std::int64_t n, int k, Action a);
  template <class T>
  T await_data(const std::string& name, std::int64_t n, int k);
  void check_peers_and_interrupt(std::int64_t n, int k);
  void fail(const std::string& who, std::int64_t n, int k, const std::string& why);
  void stop_all(const std::string& reason);
  double ramp(std::int64_t n) const;
  /// A trimmed run: records step n's blade loads at steady controls; after a whole revolution of them
  /// asks the trim law and moves the controls. Returns whether the run is trimmed.
  bool trim_step(std::int64_t n, const BladeLoads& f);
  PitchControls controls_at(double psi) const;
  /// The revolution just recorded repeats the steady one before it (or the wait is over).
  bool settled_revolution();
  TrimState trim_state() const;
  void restore_trim(const TrimState& t);

  Transport& transport_;
  CouplingSettings s_;
  CoordinatorObserver* observer_;
  std::unique_ptr<Acceleration> acceleration_;
  const std::atomic<bool>* interrupt_ = nullptr;
  // trim: the controls of the step being coupled, the ramp from -> to from azimuth psi_change_, and
  // the revolution's samples
  PitchControls step_controls_, from_, to_;
  double psi_change_ = 0;
  bool trimmed_ = false;
  TrimRevolution recording_, before_;
  int trim_waited_ = 0;  // steady revolutions since the last change
};

}  // namespace rotor::coupling
