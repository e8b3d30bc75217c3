#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>

#include "coupling_scheme_cases.hpp"
#include "rotor/coupling/memory_transport.hpp"
#include "rotor/coupling/motion_sampling.hpp"

using namespace rotor::coupling;
using namespace rotor::coupling::testing;

namespace {
TransportFactory memory_factory(const std::string& run) {
  auto bus = std::make_shared<MemoryBus>();
  return [bus, run](Subscriptions s) { return std::make_unique<MemoryTransport>(bus, run, s); };
}

// Runs a problem over the memory transport with participants that keep their checkpoints in memory
// (store), as rotor-run would over DDS with checkpoint files; a restart resumes from them and from the
// coordinator's own checkpoint of the first run.
struct CheckpointedRuns {
  std::map<std::string, std::map<std::int64_t, BladeMotion>> store;
  std::mutex m;
  std::vector<std::int64_t> saved;
  std::map<std::int64_t, CoordinatorState> coordinator;  // the coordinator's checkpoints

  NodeHooks hooks_of(const std::string& who) {
    NodeHooks h;
    h.save_checkpoint = [this, who](std::int64_t step, const BladeMotion& s) {
      std::lock_guard lock(m);
      store[who][step] = s;
      saved.push_back(step);
    };
    h.restore_checkpoint = [this, who](std::int64_t step) {
      std::lock_guard lock(m);
      return store.at(who).at(step);
    };
    return h;
  }

  /// make_trim: a fresh trim law for each run (null: untrimmed).
  std::vector<StepRecord> run(const CoupledProblem& p, const std::string& id, std::int64_t restart_step,
                              const std::function<std::shared_ptr<TrimLaw>()>& make_trim = {}) {
    auto bus = std::make_shared<MemoryBus>();
    auto make = [bus, id](Subscriptions s) { return std::make_unique<MemoryTransport>(bus, id, s); };
    auto flow_t = make(participant_subscriptions("flow"));
    auto struct_t = make(participant_subscriptions("structure"));
    auto coord_t = make(coordinator_subscriptions());
    std::thread flow([&] {
      Participant part(*flow_t, {"flow", "flow"});
      part.join(Duration(5000));
      run_mock_flow_node(part, p.flow, Duration(5000), hooks_of("flow"));
    });
    std::thread structure([&] {
      Participant part(*struct_t, {"structure", "structure"});
      part.join(Duration(5000));
      run_linear_structure_node(part, LinearTestStructure(p.structure), Duration(5000),
                                hooks_of("structure"));
    });
    auto s = p.coupling;
    s.restart_step = restart_step;
    if (restart_step > 0) s.restart_state = coordinator.at(restart_step);
    if (make_trim) s.trim = make_trim();
    Recorder rec;
    const auto outcome = Coordinator(*coord_t, s, &rec).run();
    flow.join();
    structure.join();
    EXPECT_TRUE(outcome.ok()) << outcome.message;
    if (restart_step == 0) coordinator = rec.checkpoints;
    return rec.steps;
  }
};
}  // namespace

TEST(CouplingMemory, ExplicitSchemeReproducesTheHandComputedSequence) {
  check_explicit_sequence(memory_factory("run-explicit"));
}

TEST(CouplingMemory, ImplicitSchemeConvergesAndAitkenBeatsConstantRelaxation) {
  check_aitken_beats_constant(memory_factory("run-implicit"));
}

TEST(CouplingMemory, PeriodicityEndsTheRunAtTheSteadyState) {
  auto p = linear_problem(-0.4, 36 * 50);
  p.coupling.periodicity_tolerance = 1e-9;
  const auto r = run_coupled(memory_factory("run-periodic"), p);
  ASSERT_EQ(r.outcome.kind, RunOutcome::Kind::kPeriodic) << r.outcome.message;
  // w_n approaches the periodic solution geometrically with factor |G/k| = 0.4 per step.
  EXPECT_LT(r.outcome.step, 36 * 50);
  EXPECT_EQ(r.outcome.step % 36, 0);
  EXPECT_LT(r.record.steps.back().periodicity, 1e-9);
}

TEST(CouplingMemory, StartRampIsSmoothFromZeroToOne) {
  const double pi = 3.141592653589793;
  EXPECT_EQ(start_ramp(0.0, pi), 0.0);
  EXPECT_NEAR(start_ramp(0.5 * pi, pi), 0.5, 1e-15);
  EXPECT_NEAR(start_ramp(0.25 * pi, pi), 0.5 * (1 - std::sqrt(0.5)), 1e-15);
  EXPECT_EQ(start_ramp(pi, pi), 1.0);
  EXPECT_EQ(start_ramp(7.0, pi), 1.0);
  EXPECT_EQ(start_ramp(0.0, 0.0), 1.0) << "no ramp";
  // slope zero at both ends: no jump in the rate of the loads either
  const double h = 1e-6;
  EXPECT_LT(start_ramp(h, pi) / h, 1e-5);
  EXPECT_LT((1 - start_ramp(pi - h, pi)) / h, 1e-5);
}

// A start ramp over 6 of the 12 steps: the hand-computed sequence with the relayed data scaled, ramp
// factors below 1 up to step 4 and 1 from step 5 on; the record keeps the flow's own loads, before the ramp.
TEST(CouplingMemory, StartRampScalesTheRelayedMotionAndLoads) {
  const auto r = check_explicit_sequence(memory_factory("run-ramp"), 6);
  const auto p = linear_problem(-0.4, 12);
  ASSERT_EQ(r.record.steps.size(), 12u);
  for (int n = 0; n < 12; ++n) {
    const auto& rec = r.record.steps[n];
    if (n < 5) {
      EXPECT_LT(rec.ramp, 1.0) << "step " << n;
    } else {
      EXPECT_EQ(rec.ramp, 1.0) << "step " << n;
    }
    const double psi = p.coupling.omega_rad_s * (n + 1) * p.coupling.dt_s;
    const double w_flow = n == 0 ? 0.0 : r.record.steps[n - 1].motion.w.back() * rec.ramp;
    EXPECT_NEAR(rec.loads.fz.back(),
                quadratic_load(p, p.structure.stations.back(), psi) + p.flow.flap_gain * w_flow, 1e-9)
        << "step " << n;
  }
}

TEST(CouplingMemory, AKilledParticipantStopsTheRunNamingIt) {
  auto bus = std::make_shared<MemoryBus>();
  auto make = [bus](Subscriptions s) { return std::make_unique<MemoryTransport>(bus, "run-kill", s); };
  auto p = linear_problem(-0.4, 1000000);
  p.flow.solve_delay_s = 0.001;
  std::thread killer([bus] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    bus->kill("run-kill", "structure");
  });
  const auto r = run_coupled(make, p);
  killer.join();
  EXPECT_EQ(r.outcome.kind, RunOutcome::Kind::kFailed);
  EXPECT_EQ(r.outcome.participant, "structure");
  EXPECT_GT(r.outcome.step, 0);
  EXPECT_NE(r.outcome.message.find("structure"), std::string::npos);
  EXPECT_NE(r.outcome.message.find("step " + std::to_string(r.outcome.step)), std::string::npos);
}

TEST(CouplingMemory, AParticipantThatHangsPastTheTimeoutStopsTheRun) {
  auto p = linear_problem(-0.4, 10);
  p.flow.solve_delay_s = 1.0;
  p.coupling.timeout = Duration(200);
  const auto r = run_coupled(memory_factory("run-hang"), p);
  EXPECT_EQ(r.outcome.kind, RunOutcome::Kind::kFailed);
  EXPECT_EQ(r.outcome.participant, "flow");
  EXPECT_EQ(r.outcome.step, 0);
  EXPECT_NE(r.outcome.message.find("did not answer"), std::string::npos) << r.outcome.message;
}

// A participant that never reports ready (a structure that never starts, or a flow node whose own
// start outlasts the timeout) stops the run at set-up, naming it and the setting to raise.
TEST(CouplingMemory, AParticipantNeverReadyStopsTheRunNamingTheTimeoutSetting) {
  auto bus = std::make_shared<MemoryBus>();
  auto make = [bus](Subscriptions s) { return std::make_unique<MemoryTransport>(bus, "run-never-ready", s); };
  auto p = linear_problem(-0.4, 10);
  p.coupling.timeout = Duration(300);
  auto flow_t = make(participant_subscriptions("flow"));
  auto coord_t = make(coordinator_subscriptions());
  std::thread flow([&] {
    Participant part(*flow_t, {"flow", "flow"});
    part.join(Duration(2000));
    try {
      run_mock_flow_node(part, p.flow, Duration(2000));
    } catch (const CouplingTimeout&) {  // the coordinator gave up: no command comes
    }
  });
  Coordinator coordinator(*coord_t, p.coupling);
  const RunOutcome r = coordinator.run();
  flow.join();
  EXPECT_EQ(r.kind, RunOutcome::Kind::kFailed);
  EXPECT_EQ(r.participant, "structure");
  EXPECT_NE(r.message.find("coupling.timeout"), std::string::npos) << r.message;
}

TEST(CouplingMemory, NonFiniteLoadsStopTheRunNamingTheSender) {
  auto p = linear_problem(-0.4, 10);
  p.flow.components[0].mean = std::nan("");
  const auto r = run_coupled(memory_factory("run-nan"), p);
  EXPECT_EQ(r.outcome.kind, RunOutcome::Kind::kFailed);
  EXPECT_EQ(r.outcome.participant, "flow");
  EXPECT_NE(r.outcome.message.find("NaN"), std::string::npos) << r.outcome.message;
}

TEST(CouplingMemory, CheckpointsAreCommandedAtRevolutionBoundaries) {
  auto bus = std::make_shared<MemoryBus>();
  auto p = linear_problem(-0.4, 36 * 3);
  p.coupling.checkpoint_revolutions = 1;
  std::vector<std::int64_t> saved;
  std::mutex m;
  auto make = [bus](Subscriptions s) { return std::make_unique<MemoryTransport>(bus, "run-cp", s); };
  auto flow_t = make(participant_subscriptions("flow"));
  auto struct_t = make(participant_subscriptions("structure"));
  auto coord_t = make(coordinator_subscriptions());
  NodeHooks hooks;
  hooks.save_checkpoint = [&](std::int64_t step, const BladeMotion&) {
    std::lock_guard lock(m);
    saved.push_back(step);
  };
  std::thread flow([&] {
    Participant part(*flow_t, {"flow", "flow"});
    part.join(Duration(5000));
    run_mock_flow_node(part, p.flow, Duration(5000), hooks);
  });
  std::thread structure([&] {
    Participant part(*struct_t, {"structure", "structure"});
    part.join(Duration(5000));
    run_linear_structure_node(part, LinearTestStructure(p.structure), Duration(5000), hooks);
  });
  const auto outcome = Coordinator(*coord_t, p.coupling).run();
  flow.join();
  structure.join();
  ASSERT_TRUE(outcome.ok()) << outcome.message;
  std::sort(saved.begin(), saved.end());
  EXPECT_EQ(saved, (std::vector<std::int64_t>{36, 36, 72, 72}));  // both participants, after revolutions 1, 2
}

// DESIGN.md 4: a restart resumes all participants from the last common checkpoint and must reproduce
// the uninterrupted run. Run A: 3 revolutions, checkpoints at the revolution boundaries. Run B: the same
// case restarted from A's checkpoints of step 72 (the start of revolution 3): its steps must be A's to the
// bit, and it must command no checkpoint at the step it starts from.
TEST(CouplingMemory, RestartFromACheckpointReproducesTheUninterruptedRun) {
  auto p = linear_problem(-0.4, 36 * 3);
  p.flow.components[0].sin_1 = 80;  // the loads vary around the revolution
  p.coupling.checkpoint_revolutions = 1;
  CheckpointedRuns runs;
  auto run = [&](const std::string& id, std::int64_t restart_step) { return runs.run(p, id, restart_step); };
  auto& saved = runs.saved;
  auto& coordinator = runs.coordinator;
  const auto a = run("run-uninterrupted", 0);
  ASSERT_EQ(a.size(), 108u);
  EXPECT_EQ(saved, (std::vector<std::int64_t>{36, 36, 72, 72}));
  saved.clear();
  const auto b = run("run-restarted", 72);
  ASSERT_EQ(b.size(), 36u);
  EXPECT_TRUE(saved.empty()) << "no checkpoint at the step the restart starts from";
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto& ra = a[72 + i];
    ASSERT_EQ(b[i].step, ra.step);
    EXPECT_EQ(b[i].motion.w, ra.motion.w) << "step " << ra.step;
    EXPECT_EQ(b[i].loads.fz, ra.loads.fz) << "step " << ra.step;
  }
  // the coordinator's own checkpoint: the periodicity check goes on as if uninterrupted
  ASSERT_EQ(coordinator.count(72), 1u);
  EXPECT_EQ(coordinator.at(72).last_revolution.size(), 36u) << "one revolution of channels";
  EXPECT_FALSE(coordinator.at(72).trim) << "an untrimmed run has no trim state";
  ASSERT_FALSE(std::isnan(a.back().periodicity));
  EXPECT_EQ(b.back().periodicity, a.back().periodicity);
  // a restart step beyond the run's end is refused with the setting to change
  auto s = p.coupling;
  s.restart_step = 108;
  MemoryTransport t(std::make_shared<MemoryBus>(), "run-bad-restart", coordinator_subscriptions());
  try {
    Coordinator c(t, s);
    ADD_FAILURE() << "accepted a restart at the run's end";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("coupling.revolutions"), std::string::npos) << e.what();
  }
  // so is a periodicity record that is not one revolution (a checkpoint of another case)
  s.restart_step = 72;
  s.restart_state.last_revolution.assign(3, std::vector<double>(6, 0.0));
  EXPECT_THROW(Coordinator(t, s), std::invalid_argument);
}

TEST(ParticipantApi, MisuseIsCaughtWithAClearMessage) {
  auto bus = std::make_shared<MemoryBus>();
  MemoryTransport t(bus, "run-misuse", participant_subscriptions("structure"));
  Participant p(t, {"structure", "structure"});
  EXPECT_THROW(p.ready(), std::logic_error);          // ready before join
  EXPECT_THROW(p.read_loads(Duration(1)), std::logic_error);
  EXPECT_THROW(Participant(t, {"coordinator", "structure"}), std::invalid_argument);
  EXPECT_THROW(Participant(t, {"x", "aero"}), std::invalid_argument);
  EXPECT_THROW(p.join(Duration(50)), CouplingTimeout);  // no coordinator: a timeout, not a hang
}

TEST(MockFlow, LoadTableInterpolatesInTimeAndRadius) {
  const std::string path = ::testing::TempDir() + "/loads.csv";
  {
    std::ofstream f(path);
    f << "time_s,r_m,fx,fy,fz,mx,my,mz\n0,1,0,0,10,0,0,0\n0,2,0,0,20,0,0,0\n1,1,0,0,30,1,0,0\n1,2,0,0,40,1,0,0\n";
  }
  const auto table = LoadTable::read_csv(path);
  EXPECT_DOUBLE_EQ(table.at(0.5, 1.5)[2], 25.0);
  EXPECT_DOUBLE_EQ(table.at(0.25, 1.0)[2], 15.0);
  EXPECT_DOUBLE_EQ(table.at(5.0, 2.0)[2], 40.0);  // held after the end
  EXPECT_DOUBLE_EQ(table.at(0.5, 1.5)[3], 0.5);
  {
    std::ofstream f(path);
    f << "time_s,r_m,fx,fy,fz,mx,my,mz\n0,1,0,0,ten,0,0,0\n";
  }
  try {
    LoadTable::read_csv(path);
    ADD_FAILURE() << "a bad cell must be reported";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
  }
}

TEST(MockFlow, AnalyticShapesAndFeedback) {
  MockFlowSettings s;
  s.root_radius = 1;
  s.tip_radius = 3;
  s.stations = {1, 2, 3};
  s.components = {{2, MockLoadComponent::Shape::kQuadratic, 100, 10, 0},
                  {3, MockLoadComponent::Shape::kElliptic, -2, 0, 1}};
  s.flap_gain = -50;
  BladeMotion m;
  m.resize(2);
  m.r_m = {1, 3};
  m.w = {0, 0.2};
  const auto f = mock_loads(s, 0, 0.0, m);
  EXPECT_DOUBLE_EQ(f.fz[1], 0.25 * 110 - 50 * 0.1);
  EXPECT_DOUBLE_EQ(f.fz[2], 110 - 50 * 0.2);
  EXPECT_DOUBLE_EQ(f.mx[0], -2.0);   // elliptic: 1 at the root
  EXPECT_DOUBLE_EQ(f.mx[2], 0.0);    // and 0 at the tip
}

// Drives a linear structure node by hand: checkpoint, a step, restore, the same step again.
TEST(Nodes, RestoreReturnsTheStructureToItsCheckpoint) {
  auto bus = std::make_shared<MemoryBus>();
  MemoryTransport hub(bus, "run-restore", coordinator_subscriptions());
  MemoryTransport node_t(bus, "run-restore", participant_subscriptions("structure"));
  auto p = linear_problem(-0.4, 1);
  std::map<std::int64_t, BladeMotion> store;
  NodeHooks hooks;
  hooks.save_checkpoint = [&](std::int64_t step, const BladeMotion& s) { store[step] = s; };
  hooks.restore_checkpoint = [&](std::int64_t step) { return store.at(step); };
  RunSetup setup;
  setup.run_id = "run-restore";
  hub.publish(setup);
  std::thread node([&] {
    Participant part(node_t, {"structure", "structure"});
    part.join(Duration(2000));
    run_linear_structure_node(part, LinearTestStructure(p.structure), Duration(2000), hooks);
  });
  auto send = [&](std::int64_t n, Action a, double scale) {
    if (a == Action::kSolve) {
      BladeLoads f;
      f.run_id = "run-restore";
      f.origin = kCoordinatorName;
      f.step = n;
      f.resize(p.structure.stations.size());
      f.r_m = p.structure.stations;
      for (auto& v : f.fz) v = 100 * scale;
      hub.publish(f);
    }
    StepCommand c;
    c.run_id = "run-restore";
    c.target = "structure";
    c.step = n;
    c.action = a;
    c.dt_s = 0.01;
    hub.publish(c);
    ParticipantStatus st;
    while (hub.take(st, Duration(2000)))
      if (st.state == State::kDone || st.state == State::kError) return st.state;
    return State::kError;
  };
  BladeMotion m;
  ASSERT_TRUE(hub.take(m, Duration(2000)));  // initial motion
  ASSERT_EQ(send(0, Action::kSolve, 1.0), State::kDone);
  ASSERT_TRUE(hub.take(m, Duration(2000)));
  ASSERT_EQ(send(1, Action::kCheckpoint, 0), State::kDone);
  ASSERT_EQ(send(1, Action::kSolve, 2.0), State::kDone);
  ASSERT_TRUE(hub.take(m, Duration(2000)));
  const double after_first = m.dw.back();
  ASSERT_EQ(send(2, Action::kSolve, 3.0), State::kDone);  // moves on...
  ASSERT_TRUE(hub.take(m, Duration(2000)));
  ASSERT_EQ(send(1, Action::kRestore, 0), State::kDone);  // ...and back to the start of step 1
  ASSERT_TRUE(hub.take(m, Duration(2000)));               // answered with the motion it restored
  EXPECT_EQ(m.step, 1);
  EXPECT_EQ(m.iteration, -1);
  ASSERT_EQ(send(1, Action::kSolve, 2.0), State::kDone);
  ASSERT_TRUE(hub.take(m, Duration(2000)));
  EXPECT_DOUBLE_EQ(m.dw.back(), after_first);  // the rate depends on the restored start state
  StepCommand stop;
  stop.run_id = "run-restore";
  stop.target = kAllTargets;
  stop.action = Action::kStop;
  hub.publish(stop);
  node.join();
}

TEST(CouplingMemory, ParticipantsNoticeALostCoordinator) {
  auto bus = std::make_shared<MemoryBus>();
  auto make = [bus](Subscriptions s) { return std::make_unique<MemoryTransport>(bus, "run-lost-coord", s); };
  auto p = linear_problem(-0.4, 1000000);
  p.flow.solve_delay_s = 0.001;
  auto flow_t = make(participant_subscriptions("flow"));
  auto coord_t = make(coordinator_subscriptions());
  auto struct_t = make(participant_subscriptions("structure"));
  std::string flow_error;
  std::thread flow([&] {
    try {
      Participant part(*flow_t, {"flow", "flow"});
      part.join(Duration(5000));
      run_mock_flow_node(part, p.flow, Duration(60000));
    } catch (const CouplingTimeout& e) {
      flow_error = e.what();
    }
  });
  std::thread structure([&] {
    try {
      Participant part(*struct_t, {"structure", "structure"});
      part.join(Duration(5000));
      run_linear_structure_node(part, LinearTestStructure(p.structure), Duration(60000));
    } catch (const CouplingTimeout&) {
    }
  });
  std::atomic<bool> stop{false};
  std::thread coordinator([&] { Coordinator(*coord_t, p.coupling).run(&stop); });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto t0 = std::chrono::steady_clock::now();
  bus->kill("run-lost-coord", kCoordinatorName);  // its later samples vanish, as if the process died
  flow.join();
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(flow_error.find("coordinator was lost"), std::string::npos) << flow_error;
  EXPECT_LT(waited, 1.0) << "a participant must not wait out its command timeout";
  stop = true;
  coordinator.join();
  structure.join();
}

TEST(MotionSampling, HermiteIsExactForCubicBendingAndLinearForTwist) {
  // w = r^3 (w' = 3 r^2, so theta_y = -3 r^2), v = 2 - r^2, twist = 0.1 r: exact at any radius.
  BladeMotion m;
  m.resize(3);
  m.r_m = {1.0, 1.5, 3.0};
  for (std::size_t i = 0; i < 3; ++i) {
    const double r = m.r_m[i];
    m.w[i] = r * r * r;
    m.ry[i] = -3 * r * r;
    m.v[i] = 2 - r * r;
    m.rz[i] = -2 * r;
    m.rx[i] = 0.1 * r;
  }
  for (double r : {1.2, 2.0, 2.9}) {
    const auto s = sample_motion(m, r);
    EXPECT_NEAR(s.w, r * r * r, 1e-12);
    EXPECT_NEAR(s.v, 2 - r * r, 1e-12);
    EXPECT_NEAR(s.twist, 0.1 * r, 1e-12);
    EXPECT_NEAR(s.w_slope, 3 * r * r, 1e-12);
    EXPECT_NEAR(s.v_slope, -2 * r, 1e-12);
  }
  EXPECT_DOUBLE_EQ(sample_motion(m, 5.0).w, 27.0);  // held outside
}

namespace {

// Trim law for the mock flow's pitch response fz += g (r/R)^2 theta(psi): rotor thrust N_b g A theta0,
// flap moment harmonics g B theta1c and g B theta1s (A, B: the trapezoids of (r/R)^2 and r (r/R)^2 over the
// stations, as the coordinator integrates), so Newton with that diagonal sensitivity is exact but for
// the revolution measured while the controls still ramp.
struct DiagonalTrimLaw : TrimLaw {
  double jt = 0, jm = 0, target = 0, tol_t = 0, tol_m = 0;
  int blades = 2;
  PitchControls now;
  std::vector<PitchControls> history;  ///< the controls of every update
  std::array<double, 3> loads(const TrimRevolution& r) const {
    double t = 0, m1c = 0, m1s = 0;
    const double n = static_cast<double>(r.size());
    for (std::size_t i = 0; i < r.size(); ++i)
      t += blades * r.thrust[i] / n, m1c += 2 * r.flap_moment[i] * std::cos(r.psi[i]) / n,
          m1s += 2 * r.flap_moment[i] * std::sin(r.psi[i]) / n;
    return {t, m1c, m1s};
  }
  TrimUpdate update(const TrimRevolution& r) override {
    const auto [t, m1c, m1s] = loads(r);
    TrimUpdate u;
    u.trimmed = std::abs(t - target) <= tol_t && std::abs(m1c) <= tol_m && std::abs(m1s) <= tol_m;
    u.report = "thrust " + std::to_string(t) + " N";
    if (!u.trimmed) now = {now.theta0 - (t - target) / jt, now.theta1c - m1c / jm, now.theta1s - m1s / jm};
    u.next = now;
    history.push_back(now);
    return u;
  }
  bool repeats(const TrimRevolution& before, const TrimRevolution& r) const override {
    const auto a = loads(before), b = loads(r);
    return std::abs(b[0] - a[0]) <= tol_t && std::abs(b[1] - a[1]) <= tol_m && std::abs(b[2] - a[2]) <= tol_m;
  }
  std::vector<double> save() const override { return {now.theta0, now.theta1c, now.theta1s}; }
  void restore(const std::vector<double>& v) override {
    if (v.size() != 3) throw std::invalid_argument("not a DiagonalTrimLaw state");
    now = {v[0], v[1], v[2]};
  }
};

}  // namespace

// The coordinator's trim loop (operating.trim) against the mock flow's linear pitch response: the
// commanded controls start at the case's, change after each whole revolution at steady controls along a
// smoothstep over the ramp, reach the thrust target with zero first-harmonic flap moments (Newton with
// the exact sensitivity: two updates), and the run then stops at its periodic state.
TEST(CouplingMemory, TrimMovesTheCommandedControlsUntilTheLoadsReachTheTarget) {
  auto p = linear_problem(0.0, 36 * 12);
  p.flow.pitch_gain = 4000;
  p.coupling.periodicity_tolerance = 1e-3;
  auto law = std::make_shared<DiagonalTrimLaw>();
  const auto& r = p.flow.stations;
  double a = 0, b = 0;
  for (std::size_t i = 1; i < r.size(); ++i) {
    const auto f = [&](std::size_t j, int power) { return std::pow(r[j], power) / (2.5 * 2.5); };
    a += 0.5 * (f(i, 2) + f(i - 1, 2)) * (r[i] - r[i - 1]);
    b += 0.5 * (f(i, 3) + f(i - 1, 3)) * (r[i] - r[i - 1]);
  }
  law->jt = 2 * p.flow.pitch_gain * a;
  law->jm = p.flow.pitch_gain * b;
  law->target = 3000;  // N; the loads' own mean gives ~1350 N
  law->tol_t = 1.0, law->tol_m = 0.5;
  p.coupling.trim = law;
  p.coupling.start_controls = {0.02, 0.0, 0.0};
  law->now = p.coupling.start_controls;
  const auto out = run_coupled(memory_factory("run-trim"), p);
  ASSERT_TRUE(out.outcome.ok()) << out.outcome.message;
  const auto& steps = out.record.steps;
  ASSERT_FALSE(steps.empty());
  EXPECT_TRUE(steps.back().trimmed) << out.outcome.message;
  EXPECT_NE(out.outcome.message.find(", trimmed"), std::string::npos) << out.outcome.message;
  EXPECT_EQ(out.outcome.kind, RunOutcome::Kind::kPeriodic) << out.outcome.message;
  // one Newton step; every later revolution at steady controls finds the run trimmed
  ASSERT_GE(law->history.size(), 2u);
  for (std::size_t k = 1; k < law->history.size(); ++k)
    EXPECT_EQ(law->history[k].theta0, law->history[0].theta0);
  // the first revolution runs at the start controls; afterwards no step changes a control by more than
  // the smoothstep's steepest slope allows (1.5 x the change over the ramp's 9 steps)
  for (int n = 0; n < 36; ++n) EXPECT_EQ(steps[n].controls.theta0, 0.02) << "step " << n;
  double largest = 0;
  for (const auto& c : law->history) largest = std::max(largest, std::abs(c.theta0 - 0.02));
  for (std::size_t n = 1; n < steps.size(); ++n)
    EXPECT_LE(std::abs(steps[n].controls.theta0 - steps[n - 1].controls.theta0), 1.5 * largest / 9 + 1e-12)
        << "step " << n;
  // the last revolution's loads from the records: thrust at the target, no first-harmonic flap moment
  double t = 0, m1c = 0, m1s = 0;
  for (std::size_t n = steps.size() - 36; n < steps.size(); ++n) {
    const auto& f = steps[n].loads;
    const double psi = p.coupling.omega_rad_s * static_cast<double>(steps[n].step + 1) * p.coupling.dt_s;
    double thrust = 0, flap = 0;
    for (std::size_t i = 1; i < f.r_m.size(); ++i) {
      const double dr = f.r_m[i] - f.r_m[i - 1];
      thrust += 0.5 * (f.fz[i] + f.fz[i - 1]) * dr;
      flap += 0.5 * (f.r_m[i] * f.fz[i] + f.r_m[i - 1] * f.fz[i - 1]) * dr;
    }
    t += 2 * thrust / 36, m1c += 2 * flap * std::cos(psi) / 36, m1s += 2 * flap * std::sin(psi) / 36;
  }
  EXPECT_NEAR(t, 3000, 1.0);
  EXPECT_NEAR(m1c, 0.0, 0.5);
  EXPECT_NEAR(m1s, 0.0, 0.5);
  // the loads' own first harmonics (cos +60, sin -30 on the quadratic shape) are cancelled by the cyclic
  EXPECT_LT(steps.back().controls.theta1c, 0.0);
  EXPECT_GT(steps.back().controls.theta1s, 0.0);
}

// A trimmed run restarts from a checkpoint taken while it trims (the controls ramping, a steady
// revolution half recorded) and goes on as the uninterrupted run to the bit: the coordinator's checkpoint
// holds the trim's controls, its revolution record and the law's state.
TEST(CouplingMemory, TrimmedRunRestartsMidTrimAndRepeatsTheUninterruptedRun) {
  auto p = linear_problem(-0.4, 36 * 5);
  p.flow.pitch_gain = 4000;
  p.coupling.checkpoint_revolutions = 1;
  p.coupling.trim_max_wait = 1;
  auto make_trim = [] {
    auto law = std::make_shared<DiagonalTrimLaw>();
    law->jt = 5000, law->jm = 3000;  // not the exact sensitivity: several updates
    law->target = 3000, law->tol_t = 1.0, law->tol_m = 0.5;
    law->now = {0.02, 0.0, 0.0};
    return law;
  };
  p.coupling.start_controls = {0.02, 0.0, 0.0};
  CheckpointedRuns runs;
  const auto a = runs.run(p, "run-trim-whole", 0, make_trim);
  ASSERT_EQ(a.size(), 180u);
  ASSERT_EQ(runs.coordinator.count(72), 1u);
  const auto& state = runs.coordinator.at(72).trim;
  ASSERT_TRUE(state) << "a trimmed run's checkpoint holds its trim state";
  EXPECT_NE(state->recording.size(), 0u) << "the checkpoint falls inside a recorded revolution";
  EXPECT_NE(a[71].controls.theta0, a[35].controls.theta0) << "the trim has moved the collective by then";
  const auto b = runs.run(p, "run-trim-restarted", 72, make_trim);
  ASSERT_EQ(b.size(), 108u);
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto& ra = a[72 + i];
    ASSERT_EQ(b[i].step, ra.step);
    EXPECT_EQ(b[i].controls.theta0, ra.controls.theta0) << "step " << ra.step;
    EXPECT_EQ(b[i].controls.theta1c, ra.controls.theta1c) << "step " << ra.step;
    EXPECT_EQ(b[i].trimmed, ra.trimmed) << "step " << ra.step;
    EXPECT_EQ(b[i].loads.fz, ra.loads.fz) << "step " << ra.step;
  }
  // without its trim state a trimmed run refuses the restart, naming what is missing
  auto s = p.coupling;
  s.trim = make_trim();
  s.restart_step = 72;
  MemoryTransport t(std::make_shared<MemoryBus>(), "run-trim-no-state", coordinator_subscriptions());
  try {
    Coordinator c(t, s);
    ADD_FAILURE() << "accepted a trimmed restart without its trim state";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no trim state"), std::string::npos) << e.what();
  }
  // nor one whose revolution record is not of this run
  s.restart_state.trim = *state;
  s.restart_state.trim->before.flap_moment.assign(5, 0.0);
  EXPECT_THROW(Coordinator(t, s), std::invalid_argument);
}
