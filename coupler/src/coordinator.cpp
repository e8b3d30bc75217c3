#include "rotor/coupling/coordinator.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

namespace rotor::coupling {
namespace {

constexpr Duration kSlice(20);  // polling granularity of liveliness and interrupt checks

std::vector<double> positions(const BladeMotion& m) {
  std::vector<double> p;
  for (const auto* c : {&m.u, &m.v, &m.w, &m.rx, &m.ry, &m.rz}) p.insert(p.end(), c->begin(), c->end());
  return p;
}

// The acceleration works on the positions (the fixed-point unknowns the flow sees); the rates follow with
// the same factor so the relaxed motion stays consistent.
BladeMotion relaxed(const BladeMotion& x, const BladeMotion& xt, const std::vector<double>& pos, double omega) {
  std::vector<double> a = x.pack();
  const std::vector<double> b = xt.pack();
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = i < pos.size() ? pos[i] : a[i] + omega * (b[i] - a[i]);
  BladeMotion out = x;
  out.unpack(a);
  return out;
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

bool finite(const BladeLoads& f) {
  for (const auto* c : {&f.r_m, &f.fx, &f.fy, &f.fz, &f.mx, &f.my, &f.mz})
    if (!all_finite(*c) || c->size() != f.r_m.size()) return false;
  return true;
}

bool finite(const BladeMotion& m) { return all_finite(m.r_m) && all_finite(m.pack()); }

double trapezoid(const std::vector<double>& x, const std::vector<double>& y) {
  double s = 0;
  for (std::size_t i = 1; i < x.size(); ++i) s += 0.5 * (y[i] + y[i - 1]) * (x[i] - x[i - 1]);
  return s;
}

}  // namespace

double start_ramp(double psi, double psi_ramp) {
  if (psi_ramp <= 0 || psi >= psi_ramp) return 1.0;
  return psi <= 0 ? 0.0 : 0.5 * (1 - std::cos(std::numbers::pi * psi / psi_ramp));
}

Subscriptions coordinator_subscriptions() {
  Subscriptions s;
  s.loads = s.motion = s.status = true;
  return s;
}

PeriodicityMonitor::PeriodicityMonitor(int steps_per_revolution) : n_(steps_per_revolution) {}

double PeriodicityMonitor::add(const std::vector<double>& channels) {
  current_.push_back(channels);
  if (static_cast<int>(current_.size()) < n_) return NAN;
  double change = NAN;
  if (!previous_.empty()) {
    change = 0;
    for (std::size_t c = 0; c < channels.size(); ++c) {
      double diff = 0, scale = 0;
      for (int i = 0; i < n_; ++i) {
        diff = std::max(diff, std::abs(current_[i][c] - previous_[i][c]));
        scale = std::max(scale, std::abs(current_[i][c]));
      }
      // Channels that are zero throughout (e.g. no lag load) do not count; others are relative.
      if (scale > 0) change = std::max(change, diff / scale);
    }
  }
  previous_ = std::move(current_);
  current_.clear();
  return change;
}

void PeriodicityMonitor::resume(std::vector<std::vector<double>> last_revolution) {
  if (static_cast<int>(last_revolution.size()) != n_)
    throw std::invalid_argument("periodicity record: " + std::to_string(last_revolution.size()) +
                                " steps, not one revolution of " + std::to_string(n_));
  previous_ = std::move(last_revolution);
  current_.clear();
}

Coordinator::Coordinator(Transport& transport, CouplingSettings settings, CoordinatorObserver* observer)
    : transport_(transport), s_(std::move(settings)), observer_(observer) {
  if (s_.relaxation == CouplingSettings::Relaxation::kAitken)
    acceleration_ = std::make_unique<AitkenRelaxation>(s_.relaxation_factor);
  else
    acceleration_ = std::make_unique<ConstantRelaxation>(s_.relaxation_factor);
  if (s_.steps_per_revolution <= 0 || s_.dt_s <= 0)
    throw std::invalid_argument("Coordinator: steps_per_revolution and dt_s must be positive");
  if (s_.restart_step > 0 && s_.restart_step >= s_.total_steps)
    throw std::invalid_argument("restart from step " + std::to_string(s_.restart_step) +
                                ": the run has only " + std::to_string(s_.total_steps) +
                                " steps; raise coupling.revolutions to go on");
  const auto& last = s_.restart_state.last_revolution;
  if (!last.empty()) PeriodicityMonitor(s_.steps_per_revolution).resume(last);  // throws if it does not fit
  from_ = to_ = step_controls_ = s_.start_controls;
  if (s_.trim && s_.restart_step > 0) {
    if (!s_.restart_state.trim)
      throw std::invalid_argument(
          "restart of a trimmed run (operating.trim) from step " + std::to_string(s_.restart_step) +
          ": the coordinator's checkpoint holds no trim state (a run of an older version, or not trimmed); "
          "start the run afresh");
    restore_trim(*s_.restart_state.trim);
  }
}

TrimState Coordinator::trim_state() const {
  return {from_, to_, psi_change_, trimmed_, trim_waited_, recording_, before_, s_.trim->save()};
}

void Coordinator::restore_trim(const TrimState& t) {
  const auto whole = static_cast<std::size_t>(s_.steps_per_revolution);
  const auto consistent = [](const TrimRevolution& r) {
    return r.thrust.size() == r.size() && r.flap_moment.size() == r.size();
  };
  if (!consistent(t.recording) || !consistent(t.before) || t.recording.size() >= whole ||
      (t.before.size() != 0 && t.before.size() != whole))
    throw std::invalid_argument("trim checkpoint: its revolution record does not fit " +
                                std::to_string(s_.steps_per_revolution) + " steps per revolution");
  from_ = t.from, to_ = t.to, psi_change_ = t.psi_change, trimmed_ = t.trimmed, trim_waited_ = t.waited;
  recording_ = t.recording, before_ = t.before;
  s_.trim->restore(t.law);
}

void Coordinator::fail(const std::string& who, std::int64_t n, int k, const std::string& why) {
  Failure f;
  f.outcome.kind = RunOutcome::Kind::kFailed;
  f.outcome.participant = who;
  f.outcome.step = n;
  f.outcome.iteration = k;
  std::ostringstream msg;
  msg << "participant '" << who << "' ";
  if (n >= 0) msg << "at step " << n << " iteration " << k << ": ";
  msg << why;
  f.outcome.message = msg.str();
  throw f;
}

void Coordinator::check_peers_and_interrupt(std::int64_t n, int k) {
  for (const auto& name : transport_.lost_peers())
    if (name == s_.flow_name || name == s_.structure_name)
      fail(name, n, k, "lost: its liveliness lapsed (process died or is frozen)");
  if (interrupt_ && interrupt_->load()) {
    Failure f;
    f.outcome.kind = RunOutcome::Kind::kInterrupted;
    f.outcome.step = n;
    f.outcome.message = "interrupted by the user at step " + std::to_string(n);
    throw f;
  }
}

void Coordinator::command(const std::string& target, std::int64_t n, int k, Action a,
                          const std::string& reason) {
  StepCommand c;
  c.run_id = transport_.run_id();
  c.target = target;
  c.step = n;
  c.iteration = k;
  c.action = a;
  c.dt_s = s_.dt_s;
  c.time_s = static_cast<double>(n) * s_.dt_s;
  c.azimuth_rad = std::fmod(s_.omega_rad_s * c.time_s, 2 * std::numbers::pi);
  c.reason = reason;
  c.has_controls = s_.trim && a == Action::kSolve;
  if (c.has_controls) c.controls = step_controls_;
  transport_.publish(c);
}

void Coordinator::await_done(const std::string& name, std::int64_t n, int k, Action a) {
  const auto deadline = std::chrono::steady_clock::now() + s_.timeout;
  ParticipantStatus st;
  for (;;) {
    check_peers_and_interrupt(n, k);
    if (std::chrono::steady_clock::now() > deadline)
      fail(name, n, k, "did not answer '" + std::string(to_string(a)) + "' within " +
                           std::to_string(s_.timeout.count() / 1000.0) + " s (hung?)");
    if (!transport_.take(st, kSlice)) continue;
    if (st.state == State::kError) fail(st.name, st.step, st.iteration, "reported an error: " + st.message);
    if (st.state == State::kLeft && (st.name == s_.flow_name || st.name == s_.structure_name))
      fail(st.name, n, k, "left the run unexpectedly" + (st.message.empty() ? "" : ": " + st.message));
    if (st.name == name && st.state == State::kDone && st.step == n && st.iteration == k && st.action == a)
      return;
  }
}

template <class T>
T Coordinator::await_data(const std::string& name, std::int64_t n, int k) {
  const auto deadline = std::chrono::steady_clock::now() + s_.timeout;
  T data;
  for (;;) {
    check_peers_and_interrupt(n, k);
    if (std::chrono::steady_clock::now() > deadline)
      fail(name, n, k, "reported done but its output never arrived");
    if (!transport_.take(data, kSlice)) continue;
    if (data.origin == name && data.step == n && data.iteration == k) break;
  }
  if (!finite(data)) fail(name, n, k, "sent NaN, Inf or inconsistent arrays (diverged?)");
  return data;
}

void Coordinator::connect() {
  // Participants watch this status writer's liveliness to notice a coordinator that dies.
  ParticipantStatus me;
  me.run_id = transport_.run_id();
  me.name = kCoordinatorName;
  me.role = kCoordinatorName;
  me.state = State::kReady;
  transport_.publish(me);
  RunSetup setup;
  setup.run_id = transport_.run_id();
  setup.case_name = s_.case_name;
  setup.case_pb = s_.case_pb;
  setup.coupling_dt_s = s_.dt_s;
  setup.total_steps = s_.total_steps;
  setup.restart_step = std::max<std::int64_t>(s_.restart_step, 0);
  transport_.publish(setup);

  std::set<std::string> ready;
  const auto deadline = std::chrono::steady_clock::now() + s_.timeout;
  ParticipantStatus st;
  while (ready.size() < 2) {
    check_peers_and_interrupt(-1, 0);
    if (std::chrono::steady_clock::now() > deadline) {
      const std::string missing = ready.count(s_.flow_name) ? s_.structure_name : s_.flow_name;
      fail(missing, -1, 0,
           "did not report ready in run '" + transport_.run_id() + "' within coupling.timeout (" +
               std::to_string(std::chrono::duration_cast<std::chrono::seconds>(s_.timeout).count()) +
               " s); a participant's own start (rotor-flow-node's rigid hover start, say) must fit in it: "
               "raise coupling.timeout");
    }
    if (!transport_.take(st, kSlice)) continue;
    if (st.state == State::kError) fail(st.name, -1, 0, "failed during set-up: " + st.message);
    if (st.state == State::kReady && (st.name == s_.flow_name || st.name == s_.structure_name)) {
      ready.insert(st.name);
      if (observer_) observer_->on_message(st.name + " ready (pid " + std::to_string(st.pid) + " on " + st.host + ")");
    }
  }
  const bool matched = wait_until([&] {
    return transport_.matched_readers(Topic::kCommand) >= 2 && transport_.matched_readers(Topic::kLoads) >= 1 &&
           transport_.matched_readers(Topic::kMotion) >= 1 && transport_.matched_readers(Topic::kStatus) >= 2;
  }, s_.timeout);
  if (!matched) fail(s_.flow_name, -1, 0, "ready, but its command or data readers never matched");
  transport_.publish(me);  // again, now that every participant's status reader has matched
}

BladeMotion Coordinator::await_initial_motion() {
  return await_data<BladeMotion>(s_.structure_name, 0, -1);
}

PitchControls Coordinator::controls_at(double psi) const {
  const double s =
      s_.control_ramp_rad > 0 ? std::clamp((psi - psi_change_) / s_.control_ramp_rad, 0.0, 1.0) : 1.0;
  const double w = s * s * (3.0 - 2.0 * s);
  return {from_.theta0 + w * (to_.theta0 - from_.theta0), from_.theta1c + w * (to_.theta1c - from_.theta1c),
          from_.theta1s + w * (to_.theta1s - from_.theta1s)};
}

// A revolution is judged only at steady controls: the one that follows a change starts when its ramp
// has ended (a ramping collective would read as a first harmonic of the flap moment and upset the
// cyclic's next step).
bool Coordinator::trim_step(std::int64_t n, const BladeLoads& f) {
  const double psi = s_.omega_rad_s * static_cast<double>(n + 1) * s_.dt_s;
  if (ramp(n) < 1 || psi <= psi_change_ + s_.control_ramp_rad) return trimmed_;
  std::vector<double> rfz(f.fz.size());
  for (std::size_t i = 0; i < rfz.size(); ++i) rfz[i] = f.r_m[i] * f.fz[i];
  recording_.psi.push_back(psi);
  recording_.thrust.push_back(trapezoid(f.r_m, f.fz));
  recording_.flap_moment.push_back(trapezoid(f.r_m, rfz));
  if (recording_.size() < static_cast<std::size_t>(s_.steps_per_revolution)) return trimmed_;
  if (!settled_revolution()) {
    before_ = std::move(recording_);
    recording_.clear();
    return trimmed_;
  }
  const TrimUpdate u = s_.trim->update(recording_);
  trimmed_ = u.trimmed;
  if (!u.trimmed) {
    from_ = controls_at(psi);
    to_ = u.next;
    psi_change_ = psi;
  }
  if (observer_) observer_->on_message("trim after step " + std::to_string(n) + ": " + u.report);
  recording_.clear(), before_.clear();
  trim_waited_ = 0;
  return trimmed_;
}

bool Coordinator::settled_revolution() {
  if (++trim_waited_ >= s_.trim_max_wait) return true;
  return before_.size() == recording_.size() && s_.trim->repeats(before_, recording_);
}

double Coordinator::ramp(std::int64_t n) const {
  return start_ramp(s_.omega_rad_s * static_cast<double>(n + 1) * s_.dt_s, s_.start_ramp_rad);
}

BladeMotion Coordinator::restore(std::int64_t n) {
  for (const auto& name : {s_.flow_name, s_.structure_name}) {
    command(name, n, 0, Action::kRestore, "restart");
    await_done(name, n, 0, Action::kRestore);
  }
  if (observer_) observer_->on_message("restarted from the checkpoints of step " + std::to_string(n));
  return await_data<BladeMotion>(s_.structure_name, n, -1);
}

BladeLoads Coordinator::solve_flow(std::int64_t n, int k, const BladeMotion& x) {
  BladeMotion relay = x;
  if (const double s = ramp(n); s < 1) {  // rates scaled alike: the ramp's own rate is left out
    std::vector<double> v = relay.pack();
    for (double& e : v) e *= s;
    relay.unpack(v);
  }
  relay.run_id = transport_.run_id();
  relay.origin = kCoordinatorName;
  relay.step = n;
  relay.iteration = k;
  transport_.publish(relay);
  command(s_.flow_name, n, k, Action::kSolve);
  await_done(s_.flow_name, n, k, Action::kSolve);
  return await_data<BladeLoads>(s_.flow_name, n, k);
}

BladeMotion Coordinator::solve_structure(std::int64_t n, int k, const BladeLoads& f) {
  BladeLoads relay = f;
  relay.origin = kCoordinatorName;
  if (const double s = ramp(n); s < 1)
    for (auto* c : {&relay.fx, &relay.fy, &relay.fz, &relay.mx, &relay.my, &relay.mz})
      for (double& e : *c) e *= s;
  transport_.publish(relay);
  command(s_.structure_name, n, k, Action::kSolve);
  await_done(s_.structure_name, n, k, Action::kSolve);
  BladeMotion out = await_data<BladeMotion>(s_.structure_name, n, k);
  return out;
}

std::pair<BladeMotion, BladeLoads> Coordinator::couple_step(std::int64_t n, const BladeMotion& start,
                                                            StepRecord& rec) {
  const bool implicit = s_.scheme == CouplingSettings::Scheme::kImplicit;
  const int max_it = implicit ? s_.max_iterations : 1;
  acceleration_->reset();
  BladeMotion x = start;
  for (int k = 0;; ++k) {
    BladeLoads f = solve_flow(n, k, x);
    BladeMotion xt = solve_structure(n, k, f);
    if (xt.size() != x.size()) fail(s_.structure_name, n, k, "changed its number of motion stations");
    const auto m = s_.convergence.evaluate(positions(x), positions(xt));
    const bool converged = !implicit || (k + 1 >= s_.min_iterations && m.converged);
    const bool last = converged || k + 1 >= max_it;
    CouplingDiagnostics d;
    d.run_id = transport_.run_id();
    d.step = n;
    d.iteration = k;
    d.time_s = (n + 1) * s_.dt_s;
    d.azimuth_deg = std::fmod(s_.omega_rad_s * d.time_s * 180 / std::numbers::pi, 360.0);
    d.revolution = static_cast<int>(n / s_.steps_per_revolution) + 1;
    d.residual_abs = m.abs;
    d.residual_rel = m.rel;
    d.converged = converged;
    d.tip_w_m = xt.w.back();
    d.tip_v_m = xt.v.back();
    d.tip_twist_rad = xt.rx.back();
    if (!last) x = relaxed(x, xt, acceleration_->next(positions(x), positions(xt)), acceleration_->last_factor());
    d.relaxation = last ? 1.0 : acceleration_->last_factor();
    transport_.publish(d);
    if (observer_) observer_->on_iteration(d);
    if (last) {
      rec.iterations = k + 1;
      rec.residual_rel = m.rel;
      rec.converged = converged;
      return {std::move(xt), std::move(f)};
    }
  }
}

void Coordinator::checkpoint(std::int64_t n, const PeriodicityMonitor& periodicity) {
  for (const auto& name : {s_.flow_name, s_.structure_name}) {
    command(name, n, 0, Action::kCheckpoint, "revolution boundary");
    await_done(name, n, 0, Action::kCheckpoint);
  }
  if (observer_) observer_->on_message("checkpoint at step " + std::to_string(n));
  if (!observer_) return;
  CoordinatorState state{periodicity.last_revolution(), std::nullopt};
  if (s_.trim) state.trim = trim_state();
  observer_->on_checkpoint(n, state);
}

void Coordinator::stop_all(const std::string& reason) {
  StepCommand c;
  c.run_id = transport_.run_id();
  c.target = kAllTargets;
  c.action = Action::kStop;
  c.reason = reason;
  transport_.publish(c);
}

RunOutcome Coordinator::run(const std::atomic<bool>* interrupt) {
  interrupt_ = interrupt;
  RunOutcome outcome;
  try {
    connect();
    BladeMotion x = await_initial_motion();
    const std::int64_t first = std::max<std::int64_t>(s_.restart_step, 0);
    if (first > 0) x = restore(first);
    PeriodicityMonitor periodicity(s_.steps_per_revolution);
    if (first > 0 && !s_.restart_state.last_revolution.empty())
      periodicity.resume(s_.restart_state.last_revolution);
    for (std::int64_t n = first; n < s_.total_steps; ++n) {
      if (s_.checkpoint_revolutions > 0 && n > first &&
          n % (s_.steps_per_revolution * s_.checkpoint_revolutions) == 0)
        checkpoint(n, periodicity);
      StepRecord rec;
      step_controls_ = controls_at(s_.omega_rad_s * static_cast<double>(n + 1) * s_.dt_s);
      auto [xn, f] = couple_step(n, x, rec);
      x = std::move(xn);
      rec.step = n;
      rec.time_s = (n + 1) * s_.dt_s;
      rec.azimuth_deg = std::fmod(s_.omega_rad_s * rec.time_s * 180 / std::numbers::pi, 360.0);
      rec.revolution = static_cast<int>(n / s_.steps_per_revolution) + 1;
      rec.periodicity = periodicity.add({x.w.back(), x.v.back(), x.rx.back(), trapezoid(f.r_m, f.fz),
                                         trapezoid(f.r_m, f.fy), trapezoid(f.r_m, f.mx)});
      rec.ramp = ramp(n);
      rec.controls = step_controls_;
      rec.trimmed = s_.trim ? trim_step(n, f) : false;
      rec.motion = x;
      rec.loads = std::move(f);
      if (observer_) observer_->on_step(rec);
      outcome.step = n + 1;
      if (s_.periodicity_tolerance > 0 && rec.periodicity < s_.periodicity_tolerance &&
          (!s_.trim || rec.trimmed)) {
        outcome.kind = RunOutcome::Kind::kPeriodic;
        char change[32];
        std::snprintf(change, sizeof change, "%.2e", rec.periodicity);
        outcome.message = "periodic steady state after " + std::to_string(rec.revolution) + " revolutions (change " +
                          change + " < " + std::to_string(s_.periodicity_tolerance) + ")";
        break;
      }
    }
    if (outcome.kind == RunOutcome::Kind::kCompleted)
      outcome.message = "completed " + std::to_string(outcome.step) + " steps";
    if (s_.trim) outcome.message += trimmed_ ? ", trimmed" : ", NOT trimmed (raise coupling.revolutions)";
    stop_all(outcome.message);
  } catch (const Failure& f) {
    outcome = f.outcome;
    stop_all(outcome.message);
  }
  return outcome;
}

}  // namespace rotor::coupling
