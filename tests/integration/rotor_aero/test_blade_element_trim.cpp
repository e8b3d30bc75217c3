// The coordinator's trim of a coupled run (operating.trim) end to end: MR-1 in forward flight, the elastic
// FE blade and the blade-element participant as three processes over DDS
// (cases/mr1_forward_trim_blade_element.pbtxt). The trim takes a flapping blade's sensitivity, corrected
// by each large step's response, and moves collective and cyclic until the rotor thrust reaches C_T
// 0.0045 and the blade's first-harmonic root flap moments vanish; the untrimmed blade flaps once per
// revolution, the trimmed one hardly. Restarted mid-trim from a checkpoint, the run ends as the
// uninterrupted one. The flapping model's sensitivity is checked against the one the coordinator measures
// on the coupled rotor.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "../coupling/process_runner.hpp"
#include "aero_case.hpp"
#include "rotor/config/case_file.hpp"

using namespace rotor::testing;
namespace fs = std::filesystem;

namespace {

constexpr int kSteps = 180;  // per revolution (coupling.azimuth_step_deg 2)
const std::string kCase = std::string(ROTOR_SOURCE_DIR) + "/cases/mr1_forward_trim_blade_element.pbtxt";

/// Amplitude of the once-per-revolution part of column c over the revolution of history rows [from, from +
/// 180).
double first_harmonic(const std::vector<std::vector<double>>& h, std::size_t from, std::size_t c) {
  double a = 0, b = 0;
  for (std::size_t i = from; i < from + kSteps; ++i) {
    const double psi = h[i][2] * M_PI / 180;
    a += 2 * h[i][c] * std::cos(psi) / kSteps, b += 2 * h[i][c] * std::sin(psi) / kSteps;
  }
  return std::hypot(a, b);
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// The coordinator's report "trim sensitivity (<what>, per deg):  T a b c  M1c a b c  M1s a b c" in log.
std::array<std::array<double, 3>, 3> sensitivity_in(const std::string& log, const std::string& what) {
  std::array<std::array<double, 3>, 3> j{};
  const std::size_t at = log.find("trim sensitivity (" + what + ", per deg):");
  EXPECT_NE(at, std::string::npos) << what << " not reported in\n" << log;
  if (at == std::string::npos) return j;
  std::istringstream line(log.substr(log.find(':', at) + 1));
  for (auto& row : j) {
    std::string name;
    line >> name >> row[0] >> row[1] >> row[2];
  }
  return j;
}

}  // namespace

// The trim's flapping blade-element model (a rigid blade flapping about the clamp at the FE blade's flap
// frequency, operating.trim FLAPPING_MODEL) against the coupled elastic rotor's own response, measured
// by the coordinator with one-degree control steps (sensitivity MEASURED) from the same start: each
// derivative within 15 % of its row's largest. The rigid blade's model would have the moments answer a
// cyclic in phase with it; the flapping blade turns them about 60 deg, as measured.
TEST(BladeElementTrim, FlappingModelSensitivityIsTheCoupledRotorsMeasuredOne) {
  const auto dir = temp_dir("be-trim-measured");
  std::string c = text_of(kCase);
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"sensitivity: FLAPPING_MODEL", "sensitivity: MEASURED"},
        {"revolutions: 70", "revolutions: 26"}}) {
    ASSERT_NE(c.find(from), std::string::npos) << from;
    c.replace(c.find(from), from.size(), to);
  }
  c.erase(c.find("measured_frequencies:"),
          c.find('\n', c.find("measured_frequencies:")) - c.find("measured_frequencies:"));
  std::ofstream(dir / "measured.pbtxt") << c;
  auto p = start(
      {bin("rotor-run"), (dir / "measured.pbtxt").string(), "--out", (dir / "run").string(), "--no-plot"},
      (dir / "run.log").string());
  ASSERT_TRUE(p.wait(std::chrono::seconds(150)));
  ASSERT_EQ(p.exit_code(), 0) << p.stderr_text();
  const auto measured = sensitivity_in(text_of(dir / "run/logs/coordinator.log"), "measured");
  const auto flapping = rotor::config::load_case_file(kCase);
  ASSERT_TRUE(flapping.ok()) << rotor::config::format_problems(flapping.problems);
  const rotor::flow::TrimJacobian model = rotor::flow_driver::trim_jacobian_of(*flapping.value);
  const char* names[3] = {"T", "M1c", "M1s"};
  for (int row = 0; row < 3; ++row) {
    const double scale =
        std::max({std::abs(measured[row][0]), std::abs(measured[row][1]), std::abs(measured[row][2])});
    for (int col = 0; col < 3; ++col) {
      const double per_deg = model[row][col] * M_PI / 180;
      std::printf("d%s/dtheta%d: model %8.1f, measured %8.1f per deg\n", names[row], col, per_deg,
                  measured[row][col]);
      EXPECT_NEAR(per_deg, measured[row][col], 0.15 * scale) << names[row] << ", control " << col;
    }
  }
  // the flap moment's answer to the lateral cyclic, turned from it by the flapping; the rigid blade's
  // (rotor-flow's own model) answers in phase with the cyclic
  const double turn_model = std::atan2(model[2][1], model[1][1]),
               turn = std::atan2(measured[2][1], measured[1][1]);
  EXPECT_GT(turn, 45 * M_PI / 180);
  EXPECT_NEAR(turn_model, turn, 5 * M_PI / 180);
  const rotor::flow::TrimJacobian rigid =
      rotor::flow_driver::trim_jacobian_of(*flapping.value, rotor::flow_driver::TrimBlade::kRigid);
  EXPECT_LT(std::abs(std::atan2(rigid[2][1], rigid[1][1])), 10 * M_PI / 180);
}

TEST(BladeElementTrim, CoupledForwardFlightReachesTheThrustWithoutOnceARevolutionFlapping) {
  const auto dir = temp_dir("be-trim");
  auto p = start({bin("rotor-run"), kCase, "--out", (dir / "run").string(), "--no-plot"},
                 (dir / "run.log").string());
  ASSERT_TRUE(p.wait(std::chrono::seconds(150)));
  ASSERT_EQ(p.exit_code(), 0) << p.stderr_text();
  EXPECT_NE(p.stderr_text().find(", trimmed"), std::string::npos) << p.stderr_text();
  // history.csv: 2 azimuth_deg, 10 tip_w_m, 12 fz_total_n (one blade), then 22-25 theta0/1c/1s_deg, trimmed
  const auto h = read_csv(dir / "run/history.csv");
  ASSERT_GT(h.size(), 4u * kSteps);
  const auto& last = h.back();
  ASSERT_EQ(last.size(), 26u);
  EXPECT_EQ(last[25], 1.0);
  const std::size_t tail = h.size() - kSteps;
  double thrust = 0;
  for (std::size_t i = tail; i < h.size(); ++i) thrust += 2 * h[i][12] / kSteps;
  const double omega_r = 800 * M_PI / 30 * 2.437;
  const double target = 0.0045 * 1.225 * M_PI * 2.437 * 2.437 * omega_r * omega_r;
  std::printf(
      "trimmed: theta0 %.3f theta1c %.3f theta1s %.3f deg, rotor thrust %.1f N (target %.1f); tip w "
      "1/rev %.4f m untrimmed (revolution 2), %.4f m trimmed\n",
      last[22], last[23], last[24], thrust, target, first_harmonic(h, kSteps, 10),
      first_harmonic(h, tail, 10));
  EXPECT_NEAR(thrust, target, 0.01 * target);  // trim.tolerance 0.005, here on the history's rows
  EXPECT_LT(last[24], -1.0) << "theta1s: the advancing side pitched down";
  EXPECT_GT(last[22], 5.0) << "theta0: more collective than the start's 5 deg for C_T 0.0045";
  // zero first-harmonic aerodynamic flap moment: the 1/rev flapping of the tip nearly gone
  EXPECT_LT(first_harmonic(h, tail, 10), 0.2 * first_harmonic(h, kSteps, 10));
  // the commanded controls are continuous (ramped): no step moves the collective by more than 0.2 deg
  for (std::size_t i = 1; i < h.size(); ++i) EXPECT_LT(std::abs(h[i][22] - h[i - 1][22]), 0.2) << "row " << i;

  // Restarted from its checkpoint of revolution 10 (mid-trim, a steady revolution half recorded, the
  // last Newton step's secant update still to come), the run goes on as the uninterrupted one: the same
  // history to the bit.
  const auto restarted = dir / "restarted";
  fs::copy(dir / "run", restarted, fs::copy_options::recursive);
  std::ofstream(restarted / "checkpoints.csv") << "step\n900\n1800\n";
  auto q = start({bin("rotor-run"), kCase, "--out", restarted.string(), "--restart"},
                 (dir / "restarted.log").string());
  ASSERT_TRUE(q.wait(std::chrono::seconds(150)));
  ASSERT_EQ(q.exit_code(), 0) << q.stderr_text();
  EXPECT_NE(q.stderr_text().find("restarting from the checkpoints of step 1800"), std::string::npos)
      << q.stderr_text();
  ASSERT_LT(1800u, h.size());
  EXPECT_EQ(h[1799][25], 0.0) << "revolution 10 is not trimmed yet";
  EXPECT_EQ(text_of(restarted / "history.csv"), text_of(dir / "run/history.csv"));
  // its plots include the commanded controls (scripts/plot_history.py's trim panel)
  EXPECT_TRUE(is_png(restarted / "history.png")) << q.stderr_text();
}
