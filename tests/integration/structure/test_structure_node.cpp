// The FE beam structure participant against the mock flow node over DDS, as separate processes: its tip
// history equals the standalone rotor-beam on the same loads, and a killed mock flow stops the run.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "../coupling/process_runner.hpp"
#include "app_common.hpp"

using namespace rotor;
using namespace rotor::testing;
namespace fs = std::filesystem;

namespace {
const std::string kCase = std::string(ROTOR_SOURCE_DIR) + "/cases/mr1_beam_mock_flow.pbtxt";
}

TEST(StructureNode, CoupledTipHistoryEqualsRotorBeamOnTheSameLoads) {
  const auto dir = temp_dir("structure-node");
  auto coupled = start({bin("rotor-run"), kCase, "--out", (dir / "coupled").string()}, (dir / "run.log").string());
  auto alone = start({bin("rotor-beam"), kCase, "--loads", "case", "--out", (dir / "alone").string()},
                     (dir / "beam.log").string());
  ASSERT_TRUE(coupled.wait(std::chrono::seconds(90)) && alone.wait(std::chrono::seconds(90)));
  ASSERT_EQ(coupled.exit_code(), 0) << coupled.stderr_text();
  ASSERT_EQ(alone.exit_code(), 0) << alone.stderr_text();
  const auto history = read_csv(dir / "coupled/history.csv");  // 8-11: tip u, v, w, twist_deg
  const auto tip = read_csv(dir / "alone/tip.csv");            // 3-6:  tip u, v, w, twist_deg
  ASSERT_EQ(history.size(), 144u);
  ASSERT_EQ(tip.size(), history.size());
  double max_w = 0;
  for (std::size_t n = 0; n < tip.size(); ++n) {
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(history[n][8 + c], tip[n][3 + c], 1e-12 * std::max(1e-3, std::abs(tip[n][3 + c])))
          << "step " << n << " channel " << c;
    max_w = std::max(max_w, std::abs(tip[n][5]));
  }
  // The comparison means something only if the blade moved: centimetres of tip flap under ~300 N/m.
  EXPECT_GT(max_w, 0.005);
}

// A case with cyclic pitch: the structure participant and rotor-beam both turn the blade to the case's
// pitch schedule every step (BladeDynamics::set_pitch) and stay equal. At once per revolution the
// feathering inertia -I_p theta'' = I_p Omega^2 (theta - theta0) all but cancels the change of the
// propeller moment -Omega^2 (I_m2 - I_m1) (theta - theta0) (a thin section: I_m1 << I_m2), the reason
// rigid feathering has its natural frequency at 1/rev: the tip twist moves a little, far less than the
// 0.57 deg that either alone would twist it (3.16 deg of cyclic at 1000 rpm, GJ 827.5 N m^2).
TEST(StructureNode, CyclicPitchTurnsTheBladeAlikeInTheNodeAndRotorBeam) {
  const auto dir = temp_dir("structure-node-cyclic");
  std::ifstream in(kCase);
  std::string text(std::istreambuf_iterator<char>(in), {});
  const std::string collective = "collective_deg: 5";
  ASSERT_NE(text.find(collective), std::string::npos);
  text.replace(text.find(collective), collective.size(),
               collective + " cyclic_cos_deg: 1 cyclic_sin_deg: -3");
  const fs::path case_file = dir / "cyclic.pbtxt";
  std::ofstream(case_file) << text;
  auto coupled =
      start({bin("rotor-run"), case_file.string(), "--out", (dir / "coupled").string(), "--no-plot"},
            (dir / "run.log").string());
  auto alone =
      start({bin("rotor-beam"), case_file.string(), "--loads", "case", "--out", (dir / "alone").string()},
            (dir / "beam.log").string());
  auto flat = start({bin("rotor-beam"), kCase, "--loads", "case", "--out", (dir / "flat").string()},
                    (dir / "flat.log").string());
  ASSERT_TRUE(coupled.wait(std::chrono::seconds(90)) && alone.wait(std::chrono::seconds(90)) &&
              flat.wait(std::chrono::seconds(90)));
  ASSERT_EQ(coupled.exit_code(), 0) << coupled.stderr_text();
  ASSERT_EQ(alone.exit_code(), 0) << alone.stderr_text();
  ASSERT_EQ(flat.exit_code(), 0) << flat.stderr_text();
  const auto history = read_csv(dir / "coupled/history.csv");
  const auto tip = read_csv(dir / "alone/tip.csv"), tip_flat = read_csv(dir / "flat/tip.csv");
  ASSERT_EQ(tip.size(), history.size());
  ASSERT_EQ(tip_flat.size(), tip.size());
  double twist_change = 0;
  for (std::size_t n = 0; n < tip.size(); ++n) {
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(history[n][8 + c], tip[n][3 + c], 1e-12 * std::max(1e-3, std::abs(tip[n][3 + c])))
          << "step " << n << " channel " << c;
    twist_change = std::max(twist_change, std::abs(tip[n][6] - tip_flat[n][6]));
  }
  std::printf("largest tip twist change by the cyclic: %.3f deg\n", twist_change);
  EXPECT_GT(twist_change, 0.005) << "the pitch schedule reached the blade";
  EXPECT_LT(twist_change, 0.2 * 0.57) << "the feathering inertia balances the propeller moment";
}

TEST(StructureNode, KillingTheMockFlowStopsTheRunNamingIt) {
  const auto dir = temp_dir("structure-node-kill");
  auto c = config::load_case_file(kCase);
  ASSERT_TRUE(c.ok());
  c.value->mutable_coupling()->set_revolutions(500);
  c.value->mutable_mock_flow()->set_solve_delay(0.002);
  const fs::path file = dir / "long.pbtxt";
  app::write_file(file.string(), config::to_text(*c.value));
  auto p = start({bin("rotor-run"), file.string(), "--out", (dir / "run").string(), "--no-plot"},
                 (dir / "run.log").string());
  // The flow pid is in the coordinator's log once it is ready.
  pid_t flow = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (flow < 0 && std::chrono::steady_clock::now() < deadline) {
    std::ifstream log(dir / "run/logs/coordinator.log");
    std::string line;
    while (std::getline(log, line))
      if (auto at = line.find("flow ready (pid "); at != std::string::npos) flow = std::atoi(line.c_str() + at + 16);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GT(flow, 0) << p.stderr_text();
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  kill(flow, SIGKILL);
  ASSERT_TRUE(p.wait(std::chrono::seconds(20)));
  EXPECT_NE(p.exit_code(), 0);
  EXPECT_NE(p.stderr_text().find("participant 'flow' at step "), std::string::npos) << p.stderr_text();
}
