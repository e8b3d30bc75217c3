#include "flow_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "flow_inflow.hpp"
#include "rotor/flow/grid_motion.hpp"

namespace rotor::flow_driver {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr double kDeg = std::numbers::pi / 180.0;

// f(a.x, b.x) for each deformation field x of a station (u, v, w, phi and the slopes; not the radius).
template <class F>
void each_field(flow::ElasticStation& a, const flow::ElasticStation& b, F f) {
  f(a.u, b.u), f(a.v, b.v), f(a.w, b.w), f(a.phi, b.phi), f(a.v_slope, b.v_slope), f(a.w_slope, b.w_slope);
}

// e with every deformation field times f.
std::vector<flow::ElasticStation> scaled(std::vector<flow::ElasticStation> e, double f) {
  for (auto& s : e) each_field(s, s, [f](double& x, double) { x *= f; });
  return e;
}

// e += f h, field by field (h at e's stations).
void add_scaled(std::vector<flow::ElasticStation>& e, const std::vector<flow::ElasticStation>& h, double f) {
  for (std::size_t m = 0; m < h.size(); ++m) each_field(e[m], h[m], [f](double& x, double y) { x += f * y; });
}
/// Least azimuth between PRESCRIBED_WAKE updates [deg]: the own tip's near-wake age for the reference
/// grid (6 chords at R = 6 c: 57 deg), the time the new circulation needs to leave the cut there.
constexpr double kMinWakePassDeg = 60.0;

/// One line on stderr about once a second: step, azimuth, residual, thrust change, ETA.
class Progress {
 public:
  explicit Progress(int total) : total_(total) {}
  void update(int done, double psi_deg, double residual, double thrust_change) {
    const auto now = Clock::now();
    if (now - last_ < std::chrono::seconds(1) && done < total_) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = done > 0 ? elapsed / done * (total_ - done) : 0.0;
    std::cerr << "rotor-flow: step " << done << "/" << total_ << "  psi " << std::fixed
              << std::setprecision(1) << psi_deg << " deg  residual " << std::scientific
              << std::setprecision(3) << residual << "  thrust change " << thrust_change << std::defaultfloat
              << "  ETA " << std::fixed << std::setprecision(0) << eta << " s" << std::defaultfloat
              << std::setprecision(6) << '\n';
  }

 private:
  int total_;
  Clock::time_point start_ = Clock::now(), last_ = Clock::now();
};

/// Fraction of the rotor speed during the hover start: a cosine ramp from 0 over r.spin_up_time.
double spin_up_fraction(const RotorSetup& r, double t) {
  return t < r.spin_up_time ? 0.5 * (1.0 - std::cos(std::numbers::pi * t / r.spin_up_time)) : 1.0;
}

std::ofstream open_log(const fs::path& p) {
  std::ofstream out(p);
  if (!out) throw std::runtime_error("cannot write " + p.string());
  out.precision(10);
  return out;
}

/// The rotor state of one step: azimuth, speed fraction, free stream and cyclic amplitude.
struct StepState {
  double psi = 0.0;         ///< blade azimuth at the end of the step [rad]
  double speed = 1.0;       ///< rotor speed / full speed (spin-up)
  double mu = 0.0;          ///< advance ratio of the step (0 in the hover start)
  flow::OperatingState op;  ///< for the blade elements
};

/// controls: the pitch controls at the step's azimuth (MotionSchedule::controls).
StepState step_state(const RotorSetup& r, double t_next, double mu, const flow::TrimControls& controls) {
  StepState s;
  s.psi = blade_azimuth(r, t_next);
  s.speed = spin_up_fraction(r, t_next);
  s.mu = mu;
  s.op = r.operating;
  s.op.omega *= s.speed;
  s.op.mu = mu;
  s.op.theta0 = controls.theta0;
  // the cyclic follows the rotor speed in the start (as MotionSchedule)
  s.op.theta1c = controls.theta1c * s.speed;
  s.op.theta1s = controls.theta1s * s.speed;
  return s;
}

/// Rotor thrust at C_T = 1e-4, below which the thrust tests (the hover stop test, the forward-flight
/// periodicity) measure on an absolute scale [N].
double thrust_floor(const RotorSetup& r) {
  const double omega_r = r.omega_rad_s * r.radius_m;
  return 1e-4 * r.rho_inf * std::numbers::pi * r.radius_m * r.radius_m * omega_r * omega_r;
}

/// Per-step record of the rotor march (history.csv, inflow.csv), the whole-blade loads, the induced
/// inflow and the thrust window of the hover stop test.
class March {
 public:
  March(const RotorSetup& r, const flow::Grid& g, const fs::path& out)
      : r_(r),
        out_(out),
        residuals_((out / "residual.csv").string()),
        history_(open_log(out / "history.csv")),
        inflow_(r),
        record_(r.dpsi_rad) {
    history_ << "step,time_nd,azimuth_deg,mu,blade_thrust_N,blade_torque_Nm,residual_l2,subiterations";
    for (const double x : r.history_stations_m) history_ << ",fz_N_m_r" << x;
    history_ << '\n';
    if (r.inflow != InflowModel::kNone) {
      inflow_log_ = open_log(out / "inflow.csv");
      inflow_log_ << "step,azimuth_deg,mu,ct,c1s,c1c,l0,l1s,l1c";
      for (int k = g.k_root; k <= g.k_tip; ++k)
        inflow_log_ << ",lambda_i_r" << g.station_r[static_cast<std::size_t>(k)] * r.chord_m;
      inflow_log_ << '\n';
    }
    window_ = std::max(1, static_cast<int>(std::lround(r.thrust_window_rad / r.dpsi_rad)));
    thrust_floor_ = thrust_floor(r);
  }

  /// The induced inflow for the coming step: the model advanced with the loads of the last step, then
  /// the downwash at the step's azimuth applied by transpiration.
  void apply_inflow(flow::PotentialSolver& s, const StepState& st) {
    if (inflow_.dynamic()) {
      const double mu_x = st.mu * std::cos(r_.shaft_tilt_rad), mu_z = st.mu * std::sin(r_.shaft_tilt_rad);
      inflow_.advance(record_, last_psi_, last_, mu_x, mu_z, st.speed >= 1.0);
      s.set_induced_velocity(inflow_.velocity(s.grid(), st.psi, st.speed));
    } else if (r_.inflow == InflowModel::kBem || r_.inflow == InflowModel::kPrescribedWake) {
      // the BEM table scaled with the rotor speed, or the wake's partial inflow once built
      s.set_induced_velocity(inflow_.velocity(s.grid(), st.psi, st.speed));
    }
  }

  /// PRESCRIBED_WAKE: too soon after the last wake update for the stop test (the ramp, then the own
  /// tip's near-wake age, ~1 rad, for the new circulation to convect out of the cut).
  bool wake_settling(double psi) const {
    return r_.inflow == InflowModel::kPrescribedWake &&
           psi - psi_wake_ < (kMinWakePassDeg + kWakeRampDeg) * kDeg;
  }

  /// PRESCRIBED_WAKE, once the march has settled: compares the CFD's C_T and Gamma_max with those that
  /// drove the present wake (the loop's fixed-point residual), and unless they agree within
  /// kWakeTolerance (or the updates are used up) rebuilds the wake from the present loads. True when
  /// the wake was rebuilt and the march goes on.
  bool next_wake_pass(flow::PotentialSolver& s, Outcome& o, double psi) {
    if (r_.inflow != InflowModel::kPrescribedWake || !o.whole_blade) return false;
    const double omega_r = r_.omega_rad_s * r_.radius_m;
    const double ct = r_.blades * o.blade.thrust /
                      (r_.rho_inf * std::numbers::pi * r_.radius_m * r_.radius_m * omega_r * omega_r);
    const double g_max = peak_circulation(r_, *o.whole_blade);
    if (passes_ > 0) {
      o.wake_ct_change = std::abs(ct / last_ct_ - 1), o.wake_gamma_change = std::abs(g_max / last_gamma_ - 1);
      o.wake_settled = o.wake_ct_change < kWakeTolerance && o.wake_gamma_change < kWakeTolerance;
    }
    if (o.wake_settled || passes_ >= r_.wake.max_updates) return false;
    WakeUpdate u = inflow_.update_wake(*o.whole_blade, ct, s.grid(), psi);
    if (u.x.empty()) return false;  // no thrust: no wake
    ++passes_, last_ct_ = u.ct, last_gamma_ = u.gamma_max, psi_wake_ = psi;
    u.azimuth_deg = psi / kDeg, u.cfd_ct = ct, u.cfd_gamma_max = g_max;
    s.set_induced_velocity(inflow_.velocity(s.grid(), psi, 1.0));
    log_wake(u);
    std::cerr << "rotor-flow: wake update " << passes_ << " at " << std::lround(u.azimuth_deg)
              << " deg: CFD C_T " << ct << ", Gamma_max " << g_max << " (Omega R^2); the wake takes C_T "
              << u.ct << ", Gamma_max " << u.gamma_max << ", tip vortex " << u.geometry.trajectory_source();
    if (u.geometry.z_table.empty()) std::cerr << " k1 " << u.geometry.k1 << ", k2 " << u.geometry.k2;
    std::cerr << '\n';
    o.wake.push_back(std::move(u));
    return true;
  }

  /// The elastic deformation the grid was moved to for the coming step and its rate (for the blade
  /// elements).
  void set_elastic(std::vector<flow::ElasticStation> e, std::vector<flow::ElasticStation> rate) {
    elastic_ = std::move(e);
    elastic_rate_ = std::move(rate);
  }

  /// One time step at the current frame; false when the solver failed (NaN or divergence).
  bool step(flow::PotentialSolver& s, Outcome& o, const StepState& st) {
    std::vector<flow::IterationRecord> h;
    o.status = s.step(&h);
    residuals_.append(h);
    ++o.steps;
    // The first sub-iteration's residual is that of the new time level before it is solved: it tends to
    // zero as the flow becomes steady, unlike the last one (the sub-iterations do not converge in 3-D).
    o.residual = h.empty() ? s.residual_l2() : h.front().residual_l2;
    whole_blade_loads(s, o, st);
    thrust_.push_back(r_.blades * o.blade.thrust);
    history_ << o.steps << ',' << s.time() << ',' << std::fmod(st.psi / kDeg, 360.0) << ',' << st.mu << ','
             << o.blade.thrust << ',' << o.blade.torque << ',' << o.residual << ',' << h.size();
    for (const auto& L : o.whole_blade->at(r_.history_stations_m)) history_ << ',' << L.fz;
    history_ << '\n';
    log_inflow(s, o, st);
    return o.status == flow::SolveStatus::Ok || o.status == flow::SolveStatus::NotConverged;
  }
  /// The loads record, the last step's loads and the inflow model's state as numbers
  /// (RotorRun::coupling_state), and back. @throws std::invalid_argument when the sizes differ.
  /// Sizes of the run files now (residual.csv, history.csv, inflow.csv), and back to them: a repeated
  /// coupling step leaves only its last repeat's rows.
  std::vector<long long> log_sizes() {
    return {residuals_.mark(), history_.tellp(),
            inflow_log_.is_open() ? static_cast<long long>(inflow_log_.tellp()) : -1};
  }
  void rewind_logs(const std::vector<long long>& sizes) {
    if (sizes.size() != 3) return;  // a state from a checkpoint: the files are this run's own
    residuals_.rewind(sizes[0]);
    rewind_csv(history_, (out_ / "history.csv").string(), sizes[1]);
    rewind_csv(inflow_log_, (out_ / "inflow.csv").string(), sizes[2]);
  }

  /// revolutions.csv (flow_run.hpp), opened at the first forward-flight revolution.
  void log_revolution(int rev, const Outcome::Revolution& rv) {
    if (!revolution_log_.is_open()) {
      revolution_log_ = open_log(out_ / "revolutions.csv");
      revolution_log_
          << "revolution,theta0_deg,theta1c_deg,theta1s_deg,thrust_N,flap_1c_Nm,flap_1s_Nm,torque_Nm,"
             "periodicity,trimmed\n";
    }
    const flow::TrimControls& c = rv.controls;
    revolution_log_ << rev << ',' << c.theta0 / kDeg << ',' << c.theta1c / kDeg << ',' << c.theta1s / kDeg
                    << ',' << rv.loads.thrust << ',' << rv.loads.flap_1c << ',' << rv.loads.flap_1s << ','
                    << r_.blades * rv.mean.torque << ',' << rv.periodicity << ',' << (rv.trimmed ? 1 : 0)
                    << '\n';
    revolution_log_.flush();
  }

  std::vector<double> save_state() const {
    std::vector<double> out;
    inflow_.save(out);
    record_.save(out);
    out.insert(out.end(), {last_.thrust, last_.torque, last_.flap_moment, last_psi_});
    return out;
  }
  void load_state(const std::vector<double>& in) {
    std::size_t pos = 0;
    inflow_.load(in, pos);
    record_.load(in, pos);
    if (pos + 4 != in.size()) throw std::invalid_argument("rotor march state: not of this case's size");
    last_ = {in[pos], in[pos + 1], in[pos + 2]};
    last_psi_ = in[pos + 3];
  }
  /// (max - min of T over the last numerics.hover_thrust_window_deg) / max(|T|, T_floor); infinite until
  /// the window has been marched. The spread over the whole window, not T(psi) - T(psi - window): the
  /// start-up thrust oscillates, and two points of an oscillation can agree by chance.
  double thrust_change() const {
    const auto n = thrust_.size();
    if (n <= static_cast<std::size_t>(window_)) return INFINITY;
    const auto [lo, hi] = std::minmax_element(thrust_.end() - window_ - 1, thrust_.end());
    return (*hi - *lo) / std::max(std::abs(thrust_.back()), thrust_floor_);
  }

 private:
  /// CFD from the root plane out, blade elements with the step's inflow inboard; one blade's thrust,
  /// torque and flap moment, recorded at the step's azimuth for the inflow forcing.
  void whole_blade_loads(const flow::PotentialSolver& s, Outcome& o, const StepState& st) {
    const auto lambda_i = inflow_.field(st.psi, st.speed);
    std::vector<SpanLoad> cfd = span_loads(flow::section_loads(s, o.lo));
    if (r_.profile_drag)
      add_profile_drag(cfd, section_onset_of(r_, st.op, st.psi, lambda_i, elastic_, elastic_rate_), r_);
    o.whole_blade.emplace(std::move(cfd),
                          blade_element_of(r_, st.op, st.psi, lambda_i, elastic_, elastic_rate_));
    last_ = integrate(o.whole_blade->at(o.whole_blade->stations(r_.root_radius_m, 0.25 * r_.chord_m)),
                      r_.precone_rad);
    last_psi_ = st.psi;
    record_.record(st.psi, last_);
    o.blade = {last_.thrust, last_.torque, last_.flap_moment};
  }

  void log_inflow(const flow::PotentialSolver& s, const Outcome& o, const StepState& st) {
    if (!inflow_log_.is_open()) return;
    const auto& f = inflow_.forcing();
    const auto& h = inflow_.harmonics();
    inflow_log_ << o.steps << ',' << std::fmod(st.psi / kDeg, 360.0) << ',' << st.mu << ',' << f.ct << ','
                << f.c1s << ',' << f.c1c << ',' << h.l0 << ',' << h.l1s << ',' << h.l1c;
    const flow::Grid& g = s.grid();
    const auto& v = s.induced_velocity();
    for (int k = g.k_root; k <= g.k_tip; ++k)
      inflow_log_ << ',' << (v.empty() ? 0.0 : -v[static_cast<std::size_t>(k)].z / r_.tip_mach);
    inflow_log_ << '\n';
  }

  void log_wake(const WakeUpdate& u) {
    if (!wake_log_.is_open()) {
      wake_log_ = open_log(out_ / "wake_inflow.csv");
      wake_log_
          << "pass,azimuth_deg,cfd_ct,cfd_gamma_max,ct,gamma_max,k1,k2,Lambda,x,lambda_bem,lambda_total,"
             "lambda_near,"
             "lambda_partial\n";
    }
    for (std::size_t m = 0; m < u.x.size(); ++m)
      wake_log_ << passes_ << ',' << u.azimuth_deg << ',' << u.cfd_ct << ',' << u.cfd_gamma_max << ',' << u.ct
                << ',' << u.gamma_max << ',' << u.geometry.k1 << ',' << u.geometry.k2 << ','
                << u.geometry.Lambda << ',' << u.x[m] << ',' << u.bem[m] << ',' << u.total[m] << ','
                << u.near[m] << ',' << u.partial[m] << '\n';
    wake_log_.flush();
  }

  const RotorSetup& r_;
  fs::path out_;
  std::ofstream wake_log_, revolution_log_;
  int passes_ = 0;
  double last_ct_ = 0.0, last_gamma_ = 0.0, psi_wake_ = 0.0;
  ResidualLog residuals_;
  std::ofstream history_, inflow_log_;
  RotorInflow inflow_;
  AzimuthLoads record_;
  flow::BladeLoadIntegrals last_;                             // one blade, last step
  std::vector<flow::ElasticStation> elastic_, elastic_rate_;  // of the coming step
  double last_psi_ = 0.0;
  std::vector<double> thrust_;  // rotor thrust (N_b x blade) per step
  int window_ = 1;
  double thrust_floor_ = 0.0;
};

/// Azimuth over which the controls move to the trim's next ones [deg].
constexpr double kControlRampDeg = 90.0;

/// The blade's motion relative to the blade frame: the pitch controls' change from the collective the
/// grid is built at plus the cyclic theta1c cos psi + theta1s sin psi, and the elastic deformation
/// (RotorRun::set_elastic_motion, by default the case's flow.elastic_motion), applied by moving the blade
/// grid (sheared: the outer boundaries stay fixed) to its position at the end of the coming step, psi
/// there. The controls are the case's until change_controls (the trim) moves them.
class MotionSchedule {
 public:
  MotionSchedule(const RotorSetup& r, const flow::Grid& g)
      : r_(r),
        ref_(g),
        weight_(flow::shearing_weights(g)),
        from_{r.operating.theta0, r.operating.theta1c, r.operating.theta1s},
        to_(from_) {
    if (!r.elastic_steady.empty()) elastic_ = [&r](double psi) { return case_elastic_motion(r, psi); };
    harmonic_ = static_cast<bool>(elastic_);
    steady_ =
        r.cyclic_cos_rad == 0 && r.cyclic_sin_rad == 0 && r.elastic_cos.empty() && r.elastic_sin.empty();
  }
  void set_elastic(ElasticMotionFn f) {
    elastic_ = std::move(f);
    harmonic_ = false;
    steady_ = false;
    at_rest_ = false;
  }
  bool active() const { return r_.cyclic_cos_rad != 0 || r_.cyclic_sin_rad != 0 || elastic_ || changed_; }
  /// The pitch controls at azimuth psi [rad]: a smoothstep from the last ones to the new over the ramp
  /// from the azimuth of the change.
  flow::TrimControls controls(double psi) const {
    const double s = ramp_rad_ > 0 ? std::clamp((psi - psi_change_) / ramp_rad_, 0.0, 1.0) : 1.0;
    const double w = s * s * (3.0 - 2.0 * s);
    return {from_.theta0 + w * (to_.theta0 - from_.theta0), from_.theta1c + w * (to_.theta1c - from_.theta1c),
            from_.theta1s + w * (to_.theta1s - from_.theta1s)};
  }
  /// From azimuth psi on, move the controls to c over ramp_rad (the trim).
  void change_controls(const flow::TrimControls& c, double psi, double ramp_rad = kControlRampDeg * kDeg) {
    from_ = controls(psi);
    to_ = c;
    psi_change_ = psi;
    ramp_rad_ = ramp_rad;
    changed_ = true;
    steady_ = false;
    at_rest_ = false;
  }
  /// amplitude: fraction of the motion applied (it follows the rotor speed during the spin-up, or the
  /// first step would move the blade impulsively).
  void apply(flow::PotentialSolver& s, double psi, double amplitude) {
    if (!active() || at_rest_) return;
    // a steady deformation, once wholly applied, leaves the grid where it is: no metrics to rebuild
    at_rest_ = steady_ && amplitude == 1.0;
    flow::BladeMotion m;
    const flow::TrimControls c = controls(psi);
    m.pitch = (c.theta0 - r_.operating.theta0) +
              amplitude * (c.theta1c * std::cos(psi) + c.theta1s * std::sin(psi));
    if (elastic_) {
      m.elastic = scaled(elastic_(psi), amplitude);
      rate_ = elastic_rate_of(m.elastic, psi, amplitude);
    }
    s.set_grid_positions(flow::deformed_positions(ref_, m, weight_));
    applied_previous_ = std::move(applied_);
    applied_ = std::move(m.elastic);
  }
  /// The elastic deformation of the last apply() (empty for a rigid blade).
  const std::vector<flow::ElasticStation>& elastic() const { return applied_; }
  const std::vector<flow::ElasticStation>& elastic_previous() const { return applied_previous_; }
  /// Back to saved deformations (RotorRun::restore): the next step's rate is taken from them.
  void set_applied(std::vector<flow::ElasticStation> e, std::vector<flow::ElasticStation> previous) {
    applied_ = std::move(e);
    applied_previous_ = std::move(previous);
    at_rest_ = false;
  }
  /// Its rate per unit nd time (empty for a rigid blade).
  const std::vector<flow::ElasticStation>& elastic_rate() const { return rate_; }
  /// The control schedule as numbers (RotorRun::CouplingState::controls): from, to (3 each), the
  /// change's azimuth, its ramp, whether the controls left the case's.
  std::vector<double> control_state() const {
    return {from_.theta0, from_.theta1c, from_.theta1s, to_.theta0,          to_.theta1c,
            to_.theta1s,  psi_change_,   ramp_rad_,     changed_ ? 1.0 : 0.0};
  }
  /// @throws std::invalid_argument when c is not a control_state().
  void set_control_state(const std::vector<double>& c) {
    if (c.size() != 9) throw std::invalid_argument("control schedule: 9 values expected");
    from_ = {c[0], c[1], c[2]};
    to_ = {c[3], c[4], c[5]};
    psi_change_ = c[6];
    ramp_rad_ = c[7];
    changed_ = c[8] != 0.0;
    if (changed_) steady_ = at_rest_ = false;
  }

 private:
  // The case's once-per-revolution motion has its rate in closed form (the azimuth advancing at the
  // rotor speed; the growth of the amplitude in the spin-up is left out). A deformation from outside is
  // known only step by step: the backward difference over the last steps' is the rate the moving grid
  // gives the CFD as well (BDF2 when the solver steps with it).
  std::vector<flow::ElasticStation> elastic_rate_of(const std::vector<flow::ElasticStation>& e, double psi,
                                                    double amplitude) const {
    if (harmonic_) return scaled(case_elastic_rate(r_, psi, amplitude * r_.omega_nd), amplitude);
    if (r_.options.time_scheme == flow::TimeScheme::BDF2)
      return elastic_bdf2_rate(e, applied_, applied_previous_, r_.options.dt);
    return elastic_difference_rate(e, applied_, r_.options.dt);
  }

  const RotorSetup& r_;
  flow::Grid ref_;
  std::vector<double> weight_;
  ElasticMotionFn elastic_;
  bool harmonic_ = false;  // elastic_ is the case's flow.elastic_motion
  std::vector<flow::ElasticStation> applied_, applied_previous_, rate_;
  bool steady_ = false;   // the motion does not depend on the azimuth
  bool at_rest_ = false;  // a steady motion wholly applied
  flow::TrimControls from_, to_;
  double psi_change_ = 0.0, ramp_rad_ = kControlRampDeg * kDeg;
  bool changed_ = false;  // the controls left the case's
};

void march_hover(const RotorSetup& r, MotionSchedule& motion, March& m, Outcome& o,
                 const std::atomic<bool>& stop) {
  Progress progress(r.hover_steps);
  o.stop_reason = "step budget (numerics.hover_steps)";
  for (int n = 0; n < r.hover_steps; ++n) {
    if (stop) {
      o.stop_reason = "interrupted";
      return;
    }
    const double t_next = o.solver->time() + r.options.dt;
    const bool spinning_up = t_next < r.spin_up_time + r.options.dt;
    // no stop test before a quarter revolution at full speed: a non-lifting rotor's thrust is flat
    // (below the floor) long before its flow has settled
    const bool settling = t_next < r.spin_up_time + 0.5 * std::numbers::pi / r.omega_nd;
    const StepState st = step_state(r, t_next, 0.0, motion.controls(blade_azimuth(r, t_next)));
    if (spinning_up) {
      flow::FrameMotion f = r.frame;
      f.omega *= st.speed;
      o.solver->set_frame(f);
    }
    m.apply_inflow(*o.solver, st);
    motion.apply(*o.solver, st.psi, st.speed);
    m.set_elastic(motion.elastic(), motion.elastic_rate());
    if (!m.step(*o.solver, o, st)) {
      o.stop_reason = std::string("solver ") + flow::to_string(o.status);
      return;
    }
    const double change = m.thrust_change();
    progress.update(n + 1, std::fmod(st.psi / kDeg, 360.0), o.residual, change);
    if (settling || m.wake_settling(st.psi)) continue;
    const bool residual_low = o.residual < r.residual_tolerance;
    const bool thrust_flat = r.thrust_tolerance > 0 && change <= r.thrust_tolerance;
    if ((residual_low || thrust_flat) && m.next_wake_pass(*o.solver, o, st.psi)) continue;
    if (residual_low) {
      o.stop_reason = "residual below numerics.residual_tolerance";
      return;
    }
    if (thrust_flat) {
      o.stop_reason = "thrust converged (numerics.hover_thrust_tolerance)";
      if (r.inflow == InflowModel::kPrescribedWake)
        o.stop_reason += o.wake_settled ? ", prescribed wake settled" : ", prescribed wake NOT settled";
      return;
    }
  }
}

/// max_n |T_n - T'_n| / max(max_n |T_n|, floor) between the blade thrusts of two revolutions.
double periodicity(const std::vector<BladeLoads>& now, const std::vector<BladeLoads>& before, double floor) {
  double diff = 0.0, scale = floor;
  for (std::size_t n = 0; n < now.size(); ++n) {
    diff = std::max(diff, std::abs(now[n].thrust - before[n].thrust));
    scale = std::max(scale, std::abs(now[n].thrust));
  }
  return diff / scale;
}

/// One time step at full rotor speed and the case's advance ratio (the hover state when it is 0): the
/// blade azimuth at the end of the step (the implicit time level), counted from the start, so the free
/// stream switches on wherever the hover start left the blade. On failure o.status and o.stop_reason
/// say why.
StepState full_speed_step(const RotorSetup& r, MotionSchedule& motion, March& m, Outcome& o) {
  const double t_next = o.solver->time() + r.options.dt;
  const StepState st = step_state(r, t_next, r.advance_ratio, motion.controls(blade_azimuth(r, t_next)));
  flow::FrameMotion f = r.frame;
  f.hub_velocity = hub_velocity(r, st.psi);
  o.solver->set_frame(f);
  m.apply_inflow(*o.solver, st);
  motion.apply(*o.solver, st.psi, 1.0);
  m.set_elastic(motion.elastic(), motion.elastic_rate());
  if (!m.step(*o.solver, o, st)) o.stop_reason = std::string("solver ") + flow::to_string(o.status);
  return st;
}

/// One revolution in forward flight, the blade loads of every step into loads (sized to the
/// revolution); false when the solver failed or the march was interrupted.
bool march_revolution(const RotorSetup& r, MotionSchedule& motion, March& m, Outcome& o,
                      const std::atomic<bool>& stop, int rev, std::vector<BladeLoads>& loads,
                      std::vector<double>& psi, Progress& progress) {
  const int steps = static_cast<int>(loads.size());
  for (int n = 0; n < steps; ++n) {
    if (stop) {
      o.stop_reason = "interrupted";
      return false;
    }
    const StepState st = full_speed_step(r, motion, m, o);
    if (o.failed()) return false;
    loads[n] = o.blade;
    psi[n] = st.psi;
    progress.update(rev * steps + n + 1, std::fmod(st.psi / kDeg, 360.0), o.residual, m.thrust_change());
  }
  return true;
}

/// A revolution's mean blade loads, its trim loads (rotor thrust, the blade's flap-moment harmonics) and
/// the controls it ended with.
Outcome::Revolution revolution_record(const RotorSetup& r, const std::vector<BladeLoads>& loads,
                                      const std::vector<double>& psi, const flow::TrimControls& controls) {
  Outcome::Revolution rv;
  const auto n = static_cast<double>(loads.size());
  std::vector<double> thrust, flap;
  for (const BladeLoads& b : loads) {
    rv.mean.thrust += b.thrust / n, rv.mean.torque += b.torque / n, rv.mean.flap_moment += b.flap_moment / n;
    thrust.push_back(b.thrust), flap.push_back(b.flap_moment);
  }
  rv.loads = flow::revolution_trim_loads(psi, thrust, flap, r.blades);
  rv.controls = controls;
  return rv;
}

void print_revolution(int rev, const Outcome::Revolution& rv, const flow::TrimController* trim) {
  std::cerr << "rotor-flow: forward-flight revolution " << rev << ": blade thrust " << rv.mean.thrust
            << " N, torque " << rv.mean.torque << " N m, flap moment 1c " << rv.loads.flap_1c << " 1s "
            << rv.loads.flap_1s << " N m";
  if (std::isfinite(rv.periodicity)) std::cerr << ", periodicity " << rv.periodicity;
  std::cerr << '\n';
  if (!trim) return;
  const flow::TrimControls& c = trim->controls();
  std::cerr << "rotor-flow: trim: rotor thrust off by " << trim->error().thrust << " N, flap moment 1c "
            << trim->error().flap_1c << " 1s " << trim->error().flap_1s
            << " N m: " << (rv.trimmed ? "trimmed" : "next") << " controls theta0 " << c.theta0 / kDeg
            << ", theta1c " << c.theta1c / kDeg << ", theta1s " << c.theta1s / kDeg << " deg\n";
}

/// The forward-flight revolutions from the hover state: each one's record into o.revolutions; the blade
/// loads of the outcome are the last revolution's means. With a trim, the controls change after every
/// untrimmed revolution and the march stops at the first trimmed one.
void march_forward(const RotorSetup& r, MotionSchedule& motion, March& m, Outcome& o,
                   const std::atomic<bool>& stop) {
  const int steps = static_cast<int>(std::lround(2 * std::numbers::pi / r.dpsi_rad));
  std::vector<BladeLoads> loads(steps), before;
  std::vector<double> psi(steps);
  std::optional<flow::TrimController> trim;
  if (r.trim)
    trim.emplace(r.trim->settings, r.trim->jacobian, motion.controls(blade_azimuth(r, o.solver->time())));
  const int revolutions = r.trim ? r.trim->max_revolutions : r.forward_revolutions;
  Progress progress(steps * revolutions);  // one for all revolutions: its ETA spans them
  for (int rev = 0; rev < revolutions; ++rev) {
    if (!march_revolution(r, motion, m, o, stop, rev, loads, psi, progress)) return;
    Outcome::Revolution rv = revolution_record(r, loads, psi, motion.controls(psi.back()));
    if (!before.empty()) rv.periodicity = periodicity(loads, before, thrust_floor(r) / r.blades);
    if (trim) o.trimmed = rv.trimmed = trim->update(rv.loads);
    o.revolutions.push_back(rv);
    o.blade = rv.mean;
    m.log_revolution(rev + 1, rv);
    print_revolution(rev + 1, rv, trim ? &*trim : nullptr);
    before = loads;
    const std::string after =
        std::to_string(rev + 1) + " revolution" + (rev > 0 ? "s" : "") + " in forward flight";
    if (trim && rv.trimmed) {
      o.stop_reason = "trimmed after " + after;
      return;
    }
    if (trim) {
      motion.change_controls(trim->controls(), psi.back());
    } else if (r.periodicity_tolerance > 0 && rv.periodicity <= r.periodicity_tolerance) {
      o.stop_reason = "periodic within numerics.forward_periodicity_tolerance after " + after;
      return;
    }
  }
  o.stop_reason = std::to_string(revolutions) + " revolution" + (revolutions > 1 ? "s" : "") +
                  " in forward flight" + (trim ? ", NOT trimmed (operating.trim.max_revolutions)" : "");
}

/// The blade grid of the case: built along +x at the collective and twist, then coned. The grid motion
/// pitches and deforms it in its coned blade frame (grid_motion.hpp).
flow::Grid blade_grid(const RotorSetup& r) {
  flow::Grid g = flow::make_blade_grid(flow::naca4(r.airfoil), r.spec);
  if (r.precone_rad != 0.0) flow::cone_blade_grid(g, r.precone_rad);
  return g;
}

}  // namespace

flow::LoadOptions rotor_load_options(const RotorSetup& r) {
  flow::LoadOptions lo;
  lo.reference = flow::CpReference::LocalSection;  // Cp and coefficients on the local section speed
  lo.free_stream_nd = r.advance_ratio * r.tip_mach;
  lo.tip_speed_nd = r.tip_mach;
  lo.chord = r.chord_m;
  lo.a_inf = r.a_inf;
  lo.rho_inf = r.rho_inf;
  return lo;
}

double blade_azimuth(const RotorSetup& r, double t) {
  const double tr = r.spin_up_time;
  if (tr <= 0) return r.omega_nd * t;
  if (t < tr)
    return r.omega_nd * (0.5 * t - tr / (2 * std::numbers::pi) * std::sin(std::numbers::pi * t / tr));
  return r.omega_nd * (t - 0.5 * tr);
}

std::vector<flow::ElasticStation> case_elastic_motion(const RotorSetup& r, double psi) {
  std::vector<flow::ElasticStation> e = r.elastic_steady;
  add_scaled(e, r.elastic_cos, std::cos(psi));
  add_scaled(e, r.elastic_sin, std::sin(psi));
  return e;
}

std::vector<flow::ElasticStation> case_elastic_rate(const RotorSetup& r, double psi, double psi_rate) {
  std::vector<flow::ElasticStation> d;
  for (const auto& s : r.elastic_steady) d.push_back({s.r});  // the steady part has no rate
  add_scaled(d, r.elastic_cos, -psi_rate * std::sin(psi));
  add_scaled(d, r.elastic_sin, psi_rate * std::cos(psi));
  return d;
}

namespace {
flow::ElasticStation elastic_at(const std::vector<flow::ElasticStation>& e, double r) {
  return e.empty() ? flow::ElasticStation{} : flow::interpolate_elastic(e, r);
}
}  // namespace

std::vector<flow::ElasticStation> elastic_difference_rate(const std::vector<flow::ElasticStation>& now,
                                                          const std::vector<flow::ElasticStation>& before,
                                                          double dt) {
  std::vector<flow::ElasticStation> d = now;
  for (auto& s : d) each_field(s, elastic_at(before, s.r), [dt](double& x, double y) { x = (x - y) / dt; });
  return d;
}

std::vector<flow::ElasticStation> elastic_bdf2_rate(const std::vector<flow::ElasticStation>& now,
                                                    const std::vector<flow::ElasticStation>& before,
                                                    const std::vector<flow::ElasticStation>& before2,
                                                    double dt) {
  std::vector<flow::ElasticStation> d = now;
  for (auto& s : d) {
    each_field(s, elastic_at(before, s.r),
               [dt](double& x, double y) { x = (3.0 * x - 4.0 * y) / (2.0 * dt); });
    each_field(s, elastic_at(before2, s.r), [dt](double& x, double y) { x += y / (2.0 * dt); });
  }
  return d;
}

struct RotorRun::State {
  State(const RotorSetup& r, const flow::Grid& g, const fs::path& out) : m(r, g, out), motion(r, g) {}
  Outcome o;
  March m;
  MotionSchedule motion;
};

RotorRun::RotorRun(const RotorSetup& r, const fs::path& out) : r_(r) {
  const flow::Grid g = blade_grid(r);
  std::cerr << "rotor-flow: " << (r.advance_ratio > 0 ? "forward flight" : "hover") << ", M_tip "
            << r.tip_mach << ", " << g.ni << "x" << g.nj << "x" << g.nk << " C-H grid, dt " << r.options.dt
            << " (c/a_inf, " << r.dpsi_rad / kDeg << " deg), inflow " << to_string(r.inflow)
            << " by transpiration\n";
  s_ = std::make_unique<State>(r, g, out);
  s_->o.lo = rotor_load_options(r);
  s_->o.solver = std::make_unique<flow::PotentialSolver>(g, r.frame, r.options);
  s_->o.solver->set_induced_velocity(induced_velocity(r, g, r.spin_up_time > 0 ? 0.0 : 1.0));
}

RotorRun::~RotorRun() = default;

void RotorRun::set_elastic_motion(ElasticMotionFn f) { s_->motion.set_elastic(std::move(f)); }

void RotorRun::command_controls(const flow::TrimControls& c, double psi_from, double psi_to) {
  s_->motion.change_controls(c, psi_from, psi_to - psi_from);
}

void RotorRun::hover(const std::atomic<bool>& stop) { march_hover(r_, s_->motion, s_->m, s_->o, stop); }

void RotorRun::forward(const std::atomic<bool>& stop) {
  if (!s_->o.failed() && s_->o.stop_reason != "interrupted")
    march_forward(r_, s_->motion, s_->m, s_->o, stop);
}

bool RotorRun::advance_to(double t_end, const std::atomic<bool>& stop) {
  Outcome& o = s_->o;
  if (o.failed()) return false;
  while (o.solver->time() + 0.5 * r_.options.dt < t_end) {
    if (stop) {
      o.stop_reason = "interrupted";
      return false;
    }
    full_speed_step(r_, s_->motion, s_->m, o);
    if (o.failed()) return false;
  }
  return true;
}

double RotorRun::azimuth() const { return blade_azimuth(r_, s_->o.solver->time()); }

std::vector<SpanLoad> RotorRun::loads_at(std::span<const double> r) const {
  if (!s_->o.whole_blade) throw std::logic_error("RotorRun::loads_at: no step has been marched");
  return s_->o.whole_blade->at(r);
}

RotorRun::CouplingState RotorRun::coupling_state() const {
  return {s_->o.solver->state(), s_->motion.elastic(),       s_->motion.elastic_previous(),
          s_->m.save_state(),    s_->motion.control_state(), s_->o.steps,
          s_->m.log_sizes()};
}

void RotorRun::restore(const CouplingState& c) {
  s_->o.solver->restore(c.solver);
  s_->motion.set_applied(c.applied, c.applied_previous);
  s_->motion.set_control_state(c.controls);
  s_->m.load_state(c.march);
  s_->m.rewind_logs(c.log_sizes);
  s_->o.steps = c.steps;
  s_->o.status = flow::SolveStatus::Ok;
}

const Outcome& RotorRun::outcome() const { return s_->o; }

Outcome RotorRun::finish() { return std::move(s_->o); }

Outcome run_rotor(const RotorSetup& r, const fs::path& out, const std::atomic<bool>& stop) {
  RotorRun run(r, out);
  run.hover(stop);
  if (r.advance_ratio > 0) run.forward(stop);
  return run.finish();
}

}  // namespace rotor::flow_driver
