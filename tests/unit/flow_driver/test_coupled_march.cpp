// RotorRun's coupled marching (flow_run.hpp), as rotor-flow-node drives it: time steps up to a given
// time under a deformation from outside, loads at any span, and the coupling state that a repeated step
// (implicit coupling) and a checkpoint go back to; the node's conversions and checkpoint (flow_node.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "case_text.hpp"
#include "flow_node.hpp"
#include "flow_run.hpp"
#include "rotor/config/case_file.hpp"

namespace fd = rotor::flow_driver;
namespace fs = std::filesystem;
using rotor::flow::ElasticStation;

namespace {

/// The case with each `from` replaced by its `to`.
fd::RotorSetup setup(const std::vector<std::pair<std::string, std::string>>& swaps = {}) {
  return fd::testing::setup_from_text(fd::testing::kTinyHover, swaps);
}

fs::path out_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("coupled-march-" + name + "-" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

/// A flap bending w = a (r / r_tip)^2 that follows the azimuth, as a structure would send it.
fd::ElasticMotionFn bending(double r_tip_chords, double amplitude) {
  return [=](double psi) {
    std::vector<ElasticStation> e;
    for (int m = 0; m <= 6; ++m) {
      const double r = r_tip_chords * m / 6.0, s = r / r_tip_chords;
      ElasticStation st;
      st.r = r;
      st.w = amplitude * std::sin(3 * psi) * s * s;
      st.w_slope = 2 * amplitude * std::sin(3 * psi) * s / r_tip_chords;
      e.push_back(st);
    }
    return e;
  };
}

}  // namespace

TEST(CoupledMarch, AdvanceToMarchesWholeStepsAndARestoredStateRepeatsThem) {
  const fd::RotorSetup r = setup();
  const std::atomic<bool> stop{false};
  const fs::path dir = out_dir("repeat");
  fd::RotorRun run(r, dir);
  run.hover(stop);
  ASSERT_FALSE(run.outcome().failed()) << run.outcome().stop_reason;
  run.set_elastic_motion(bending(r.radius_m / r.chord_m, 0.05));
  // 3.4 steps' worth of time: three steps, the last ending within half a step of it
  const double dt = r.options.dt, t0 = run.outcome().solver->time(), psi0 = run.azimuth();
  const int steps0 = run.outcome().steps;
  ASSERT_TRUE(run.advance_to(t0 + 3.4 * dt, stop));
  EXPECT_EQ(run.outcome().steps, steps0 + 3);
  EXPECT_NEAR(run.azimuth() - psi0, 3 * r.dpsi_rad, 1e-12);
  const fd::RotorRun::CouplingState saved = run.coupling_state();
  const std::vector<double> spans{0.3, 0.6, 0.9, 1.1};
  ASSERT_TRUE(run.advance_to(run.outcome().solver->time() + 4 * dt, stop));
  const auto first = run.loads_at(spans);
  for (const auto& l : first) EXPECT_TRUE(std::isfinite(l.fz) && std::isfinite(l.my)) << l.r;
  EXPECT_GT(first[2].fz, 0.0) << "a lifting blade";
  run.restore(saved);
  EXPECT_EQ(run.outcome().steps, steps0 + 3);
  ASSERT_TRUE(run.advance_to(run.outcome().solver->time() + 4 * dt, stop));
  const auto again = run.loads_at(spans);
  for (std::size_t m = 0; m < spans.size(); ++m) {
    EXPECT_EQ(again[m].fz, first[m].fz) << spans[m];
    EXPECT_EQ(again[m].fy, first[m].fy) << spans[m];
    EXPECT_EQ(again[m].mx, first[m].mx) << spans[m];
  }
  // the deformation matters: a rigid blade from the same state lifts differently
  run.restore(saved);
  run.set_elastic_motion(bending(r.radius_m / r.chord_m, 0.0));
  ASSERT_TRUE(run.advance_to(run.outcome().solver->time() + 4 * dt, stop));
  EXPECT_NE(run.loads_at(spans)[2].fz, first[2].fz);
  fs::remove_all(dir);
}

// A coupled trim's commanded controls (RotorRun::command_controls, as rotor-flow-node applies each
// StepCommand's): one more degree of collective over 30 deg of azimuth pitches the grid up, and the
// blade lifts more 80 deg later; a repeat of the commanded steps from the saved state gives the same
// loads to the bit (implicit coupling), and a restore takes the controls back too. Measured: fz +51 % at 0.6
// m, +46 % at 0.9 m. (Over 3 deg the same change rings: the blade thrust swings between 40 and 140 N for 80
// deg.)
TEST(CoupledMarch, CommandedCollectiveRaisesTheLiftAndRepeatsToTheBit) {
  const fd::RotorSetup r = setup();
  const std::atomic<bool> stop{false};
  const fs::path dir = out_dir("controls");
  fd::RotorRun run(r, dir);
  run.hover(stop);
  ASSERT_FALSE(run.outcome().failed()) << run.outcome().stop_reason;
  const fd::RotorRun::CouplingState saved = run.coupling_state();
  const double dt = r.options.dt;
  const std::vector<double> spans{0.6, 0.9};
  const auto march = [&](double extra_deg) {
    run.restore(saved);
    const double psi = run.azimuth();
    if (extra_deg != 0)
      run.command_controls({r.operating.theta0 + extra_deg * std::numbers::pi / 180, 0.0, 0.0}, psi,
                           psi + 60 * r.dpsi_rad);
    EXPECT_TRUE(run.advance_to(run.outcome().solver->time() + 160 * dt, stop));
    return run.loads_at(spans);
  };
  const auto base = march(0.0), raised = march(1.0), again = march(1.0), base_again = march(0.0);
  for (std::size_t m = 0; m < spans.size(); ++m) {
    std::printf("fz at %.1f m: %.2f N/m at the case's collective, %.2f with 1 deg more\n", spans[m],
                base[m].fz, raised[m].fz);
    // the BEM inflow stays: the angle of attack (about 2 deg at 6 deg collective) grows by the whole degree
    EXPECT_GT(raised[m].fz, 1.2 * base[m].fz) << spans[m];
  }
  for (std::size_t m = 0; m < spans.size(); ++m) EXPECT_EQ(again[m].fz, raised[m].fz) << spans[m];
  // the restore takes the controls back as well
  for (std::size_t m = 0; m < spans.size(); ++m) EXPECT_EQ(base_again[m].fz, base[m].fz) << spans[m];
  fs::remove_all(dir);
}

// The protocol's node motion (SI, DESIGN.md §3) as grid-motion stations in chords: w' = -theta_y,
// v' = theta_z, twist theta_x.
TEST(FlowNodePieces, MotionBecomesElasticStationsInChords) {
  rotor::coupling::BladeMotion m;
  m.resize(2);
  m.r_m = {0.5, 2.0};
  m.u = {0.001, 0.002}, m.v = {-0.01, -0.02}, m.w = {0.03, 0.06};
  m.rx = {-0.01, -0.02}, m.ry = {-0.04, -0.05}, m.rz = {0.003, 0.004};
  const auto e = fd::elastic_stations(m, 0.25);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_DOUBLE_EQ(e[1].r, 8.0);
  EXPECT_DOUBLE_EQ(e[1].u, 0.008);
  EXPECT_DOUBLE_EQ(e[1].v, -0.08);
  EXPECT_DOUBLE_EQ(e[1].w, 0.24);
  EXPECT_DOUBLE_EQ(e[1].phi, -0.02);
  EXPECT_DOUBLE_EQ(e[1].w_slope, 0.05);  // dw/dr is a rotation about -y
  EXPECT_DOUBLE_EQ(e[1].v_slope, 0.004);
  // the ramp over a coupling step: its ends, and from the undeformed blade
  const auto b = fd::elastic_stations(m, 0.5);
  EXPECT_DOUBLE_EQ(fd::blend(e, b, 1.0)[1].w, b[1].w);
  EXPECT_NEAR(fd::blend(e, b, 0.0)[0].w, rotor::flow::interpolate_elastic(e, b[0].r).w, 1e-15);
  EXPECT_DOUBLE_EQ(fd::blend({}, b, 0.25)[1].w, 0.25 * b[1].w);
}

// A checkpoint written and read back restores the march to the bit.
TEST(FlowNodePieces, CheckpointRoundTripRestoresTheMarch) {
  const fd::RotorSetup r = setup();
  const std::atomic<bool> stop{false};
  const fs::path dir = out_dir("checkpoint");
  fd::RotorRun run(r, dir);
  run.hover(stop);
  run.set_elastic_motion(bending(r.radius_m / r.chord_m, 0.05));
  // a trimmed run's commanded controls, still ramping at the checkpoint and after it
  const double psi = run.azimuth();
  run.command_controls({r.operating.theta0 + 0.01, 0.004, -0.006}, psi, psi + 10 * r.dpsi_rad);
  ASSERT_TRUE(run.advance_to(run.outcome().solver->time() + 2 * r.options.dt, stop));
  fd::FlowNodeState s{
      run.coupling_state(), 1.25, bending(r.radius_m / r.chord_m, 0.05)(0.3), {0.3, 0.7, 1.1}};
  rotor::config::Checkpoint cp;
  fd::save_state(s, cp);
  rotor::config::Checkpoint read;
  ASSERT_TRUE(read.ParseFromString(cp.SerializeAsString()));
  const fd::FlowNodeState back = fd::load_state(read);
  EXPECT_EQ(back.t0_nd, 1.25);
  EXPECT_EQ(back.run.steps, s.run.steps);
  EXPECT_EQ(back.run.solver.phi, s.run.solver.phi);
  EXPECT_EQ(back.run.solver.gamma_n, s.run.solver.gamma_n);
  ASSERT_EQ(back.motion_start.size(), s.motion_start.size());
  EXPECT_EQ(back.motion_start.back().w, s.motion_start.back().w);
  EXPECT_EQ(back.stations, s.stations);
  EXPECT_EQ(back.run.controls, s.run.controls);
  ASSERT_EQ(back.run.solver.x_previous.size(), s.run.solver.x_previous.size());
  EXPECT_EQ(back.run.solver.x_previous.back().z, s.run.solver.x_previous.back().z);
  const std::vector<double> spans{0.5, 1.0};
  const double t = run.outcome().solver->time() + 3 * r.options.dt;
  ASSERT_TRUE(run.advance_to(t, stop));
  const auto first = run.loads_at(spans);
  run.restore(back.run);
  ASSERT_TRUE(run.advance_to(t, stop));
  EXPECT_EQ(run.loads_at(spans)[1].fz, first[1].fz);
  // a restarted flow node skips its rigid start: the checkpoint restored into a run that never marched
  // goes on to the same loads, to the bit
  const fs::path fresh_dir = out_dir("checkpoint-fresh");
  fd::RotorRun fresh(r, fresh_dir);
  fresh.set_elastic_motion(bending(r.radius_m / r.chord_m, 0.05));
  fresh.restore(back.run);
  ASSERT_TRUE(fresh.advance_to(t, stop));
  const auto again = fresh.loads_at(spans);
  for (std::size_t m = 0; m < spans.size(); ++m) {
    EXPECT_EQ(again[m].fz, first[m].fz) << spans[m];
    EXPECT_EQ(again[m].fy, first[m].fy) << spans[m];
    EXPECT_EQ(again[m].mx, first[m].mx) << spans[m];
  }
  fs::remove_all(fresh_dir);
  // a checkpoint of something else names what is missing
  rotor::config::Checkpoint other;
  other.add_vectors()->set_name("q");
  EXPECT_THROW(fd::load_state(other), std::runtime_error);
  fs::remove_all(dir);
}

// In forward flight the Drees and Pitt-Peters inflow evolve with the loads: the coupling state carries
// them (and the loads record they read), so a repeated step is the same to the bit.
TEST(CoupledMarch, DynamicInflowStateIsRestoredWithTheSolver) {
  for (const char* model : {"PITT_PETERS", "DREES"}) {
    const fd::RotorSetup rm = setup({{"collective_deg: 6 }", "collective_deg: 6 advance_ratio: 0.2 }"},
                                     {"model: BEM", std::string("model: ") + model}});
    const std::atomic<bool> stop{false};
    const fs::path dir = out_dir(std::string("inflow-") + model);
    fd::RotorRun run(rm, dir);
    run.hover(stop);
    const double dt = rm.options.dt;
    ASSERT_TRUE(run.advance_to(run.outcome().solver->time() + 6 * dt, stop)) << model;
    const fd::RotorRun::CouplingState saved = run.coupling_state();
    EXPECT_FALSE(saved.march.empty());
    const std::vector<double> spans{0.9};
    ASSERT_TRUE(run.advance_to(run.outcome().solver->time() + 5 * dt, stop));
    const double first = run.loads_at(spans)[0].fz;
    const auto inflow_first = run.outcome().solver->induced_velocity();
    run.restore(saved);
    ASSERT_TRUE(run.advance_to(run.outcome().solver->time() + 5 * dt, stop));
    EXPECT_EQ(run.loads_at(spans)[0].fz, first) << model;
    ASSERT_EQ(run.outcome().solver->induced_velocity().size(), inflow_first.size());
    EXPECT_EQ(run.outcome().solver->induced_velocity()[8].z, inflow_first[8].z) << model;
    EXPECT_NE(inflow_first[8].z, 0.0) << model << ": the inflow is applied";
    fs::remove_all(dir);
  }
}

// The prescribed wake settled in the hover start is part of the coupling state, so a restarted flow node
// that skips that start (restoring the checkpoint into a run that never marched) applies the same
// partial inflow and gives the same loads, to the bit.
TEST(CoupledMarch, PrescribedWakeInflowIsRestoredIntoARunThatNeverMarched) {
  const fd::RotorSetup r =
      setup({{"hover_steps: 40", "hover_steps: 1500"}, {"model: BEM", "model: PRESCRIBED_WAKE"}});
  const std::atomic<bool> stop{false};
  const fs::path dir = out_dir("wake"), fresh_dir = out_dir("wake-fresh");
  fd::RotorRun run(r, dir);
  run.hover(stop);
  ASSERT_FALSE(run.outcome().failed()) << run.outcome().stop_reason;
  ASSERT_TRUE(run.advance_to(run.outcome().solver->time() + 2 * r.options.dt, stop));
  const fd::RotorRun::CouplingState saved = run.coupling_state();
  EXPECT_GT(saved.march.size(), 20u) << "the wake's stations are in the state";
  const std::vector<double> spans{0.5, 0.9, 1.1};
  const double t = run.outcome().solver->time() + 4 * r.options.dt;
  ASSERT_TRUE(run.advance_to(t, stop));
  const auto first = run.loads_at(spans);
  const auto inflow_first = run.outcome().solver->induced_velocity();
  fd::RotorRun fresh(r, fresh_dir);
  fresh.restore(saved);
  ASSERT_TRUE(fresh.advance_to(t, stop));
  const auto again = fresh.loads_at(spans);
  for (std::size_t m = 0; m < spans.size(); ++m) EXPECT_EQ(again[m].fz, first[m].fz) << spans[m];
  ASSERT_EQ(fresh.outcome().solver->induced_velocity().size(), inflow_first.size());
  EXPECT_EQ(fresh.outcome().solver->induced_velocity()[8].z, inflow_first[8].z);
  EXPECT_NE(inflow_first[8].z, 0.0) << "the wake's inflow is applied";
  fs::remove_all(dir);
  fs::remove_all(fresh_dir);
}
