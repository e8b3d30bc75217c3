// The FE beam structure participant against the mock flow node over DDS, as separate processes: its tip
// history equals the standalone rotor-beam on the same loads, and a killed mock flow stops the run.
#include <gtest/gtest.h>

#include <cmath>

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
