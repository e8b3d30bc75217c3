// Induced inflow in forward flight by rotor-flow (Drees linear inflow, Pitt-Peters dynamic inflow),
// checked against the inflow models' own equations and against the planar-wake-only run. The case is
// the small forward-flight case of forward_flight_test.cpp (Caradonna-Tung blade, M_tip 0.52, mu 0.2,
// 49x13x16 grid, 0.5 deg steps, 240 hover steps then one revolution) at 8 deg collective.
//
// inflow.csv (flow_run.hpp): step,azimuth_deg,mu,ct,c1s,c1c,l0,l1s,l1c, then the induced inflow ratio
// lambda_i actually handed to the solver at each CFD blade station (column lambda_i_r<radius in m>),
// read back from PotentialSolver::induced_velocity(). The models write
// lambda_i(x, psi) = l0 + l1s x sin psi + l1c x cos psi.
#include <algorithm>
#include <cstdio>
#include <numbers>

#include "rotor/flow/inflow.hpp"
#include "rotor_flow_support.hpp"

using namespace rotor::flow_validation;

namespace {

const fs::path kCase = kSource / "cases/caradonna_tung_forward_0deg_mu020.pbtxt";
const fs::path kPittPetersCase =
    kSource / "tests/validation/flow_driver/caradonna_tung_forward_8deg_mu020_pitt_peters.pbtxt";
constexpr int kHoverSteps = 240;
constexpr int kRevolution = 720;
// The spin-up (90 deg at 0.5 deg) is below full speed up to row 178; the Drees mean forgets the loads
// before that step's (row 177), so a row's mean starts there at the earliest.
constexpr std::size_t kFirstLoadsAtSpeed = 177;
constexpr double kRadius = 1.143;
constexpr double kDeg = std::numbers::pi / 180.0;

struct InflowLog {
  std::vector<double> x;  ///< r/R of the station columns
  std::vector<std::vector<double>> rows;
  static constexpr std::size_t kFirstStation = 9;
  double psi(std::size_t n) const { return rows[n][1] * kDeg; }
  double applied(std::size_t n, std::size_t s) const { return rows[n][kFirstStation + s]; }
  double model(std::size_t n, std::size_t s) const {
    const auto& r = rows[n];
    return r[6] + r[7] * x[s] * std::sin(psi(n)) + r[8] * x[s] * std::cos(psi(n));
  }
};

InflowLog read_inflow(const fs::path& p) {
  InflowLog log;
  std::ifstream in(p);
  std::string header;
  std::getline(in, header);
  std::stringstream cells(header);
  const std::string tag = "lambda_i_r";
  for (std::string c; std::getline(cells, c, ',');)
    if (c.rfind(tag, 0) == 0) log.x.push_back(std::stod(c.substr(tag.size())) / kRadius);
  log.rows = rotor::testing::read_csv(p);
  return log;
}

/// Largest |applied - model| over every step, and the largest |lambda_i| (for scale).
std::pair<double, double> wiring_error(const InflowLog& log) {
  double err = 0.0, big = 0.0;
  for (std::size_t n = 0; n < log.rows.size(); ++n)
    for (std::size_t s = 0; s < log.x.size(); ++s) {
      err = std::max(err, std::abs(log.applied(n, s) - log.model(n, s)));
      big = std::max(big, std::abs(log.applied(n, s)));
    }
  return {err, big};
}

/// The revolution row whose azimuth is nearest to psi_deg.
std::size_t row_at(const InflowLog& log, double psi_deg) {
  std::size_t best = kHoverSteps;
  for (std::size_t n = kHoverSteps; n < log.rows.size(); ++n) {
    const auto gap = [&](std::size_t m) { return std::abs(std::remainder(log.rows[m][1] - psi_deg, 360.0)); };
    if (gap(n) < gap(best)) best = n;
  }
  return best;
}

FlowRun planar_wake_run() {
  static const FlowRun off = run_flow("ffi-off", kCase, {"--collective-deg", "8"});
  return off;
}

}  // namespace

// Drees: C_T is the rotor's mean over the last revolution of steps before the step (N_b x the blade
// thrust of history.csv; over all steps since the end of the spin-up when fewer), lambda0 Glauert's momentum
// inflow for it, kx = 4/3 (1 - cos chi - 1.8 mu^2) / sin chi and ky = -2 mu at chi = atan(mu / lambda0)
// (untilted shaft, mu_z = 0). Asserted against those equations at every step of the revolution (1e-8
// relative: the CSV keeps 10 digits), the applied station values against l0 + l1s x sin psi + l1c x cos psi,
// kx > 0 so that the downwash at the rear (psi = 0) exceeds that at the front (psi = 180 deg) at the outer
// stations, and the revolution-average thrust below the planar-wake-only run's (the inflow removes the lift
// excess of the planar wake).
TEST(ForwardFlightInflow, DreesInflowLoadsTheRearOfTheDiscAndLowersTheThrust) {
  const FlowRun off = planar_wake_run();
  const FlowRun on = run_flow("ffi-drees", kCase, {"--collective-deg", "8", "--inflow", "on"});
  ASSERT_EQ(off.exit_code, 0) << off.log;
  ASSERT_EQ(on.exit_code, 0) << on.log;
  EXPECT_EQ(on.text("inflow"), "Drees");
  EXPECT_EQ(off.text("inflow"), "none");
  EXPECT_FALSE(fs::exists(off.dir / "inflow.csv"));

  const InflowLog log = read_inflow(on.dir / "inflow.csv");
  const auto hist = rotor::testing::read_csv(on.dir / "history.csv");
  ASSERT_EQ(log.rows.size(), static_cast<std::size_t>(kHoverSteps + kRevolution));
  ASSERT_EQ(hist.size(), log.rows.size());
  ASSERT_GE(log.x.size(), 5u);
  const double omega_r = on.number("omega_rad_s") * kRadius;
  const double scale = 1.225 * std::numbers::pi * kRadius * kRadius * omega_r * omega_r;
  double ct_err = 0.0, l0_err = 0.0, kx_err = 0.0, ky_err = 0.0, kx_min = INFINITY;
  for (std::size_t n = kHoverSteps; n < log.rows.size(); ++n) {
    const auto& r = log.rows[n];
    // blade thrust over the previous kRevolution steps (fewer, early in the revolution: those since the
    // spin-up)
    const std::size_t first = std::max(kFirstLoadsAtSpeed, n > kRevolution ? n - kRevolution : 0);
    double mean = 0.0;
    for (std::size_t m = first; m < n; ++m) mean += hist[m][4] / static_cast<double>(n - first);
    ct_err = std::max(ct_err, std::abs(r[3] - 2 * mean / scale) / r[3]);
    const double mu = r[2], l0 = r[6];
    const auto glauert = rotor::flow::glauert_inflow(r[3], mu, 0.0);
    l0_err = std::max(l0_err, std::abs(l0 - glauert.lambda_i) / l0);
    const double chi = std::atan2(mu, l0);
    const double kx = 4.0 / 3.0 * (1 - std::cos(chi) - 1.8 * mu * mu) / std::sin(chi);
    kx_err = std::max(kx_err, std::abs(r[8] / l0 - kx));
    ky_err = std::max(ky_err, std::abs(r[7] / l0 + 2 * mu));
    kx_min = std::min(kx_min, r[8] / l0);
  }
  const auto [wiring, big] = wiring_error(log);
  const std::size_t rear = row_at(log, 0.0), front = row_at(log, 180.0), s_out = log.x.size() - 2;
  const double ratio = on.number("ct") / off.number("ct");
  std::printf(
      "Drees, mu 0.2, 8 deg: C_T %.5f vs %.5f without inflow (ratio %.3f); kx >= %.3f, ky %.3f; "
      "max errors: C_T %.2g, lambda0 %.2g, kx %.2g, ky %.2g, station values %.2g of %.3g; at r/R %.3f: "
      "lambda_i %.5f at psi %.1f deg, %.5f at psi %.1f deg\n",
      on.number("ct"), off.number("ct"), ratio, kx_min, log.rows.back()[7] / log.rows.back()[6], ct_err,
      l0_err, kx_err, ky_err, wiring, big, log.x[s_out], log.applied(rear, s_out), log.rows[rear][1],
      log.applied(front, s_out), log.rows[front][1]);
  EXPECT_LT(ct_err, 1e-8);
  EXPECT_LT(l0_err, 1e-8);
  EXPECT_LT(kx_err, 1e-8);
  EXPECT_LT(ky_err, 1e-9);
  EXPECT_LT(wiring, 1e-8 * big);
  EXPECT_GT(kx_min, 0.0);
  for (std::size_t s = log.x.size() / 2; s < log.x.size(); ++s)
    EXPECT_GT(log.applied(rear, s), log.applied(front, s)) << "r/R " << log.x[s];
  EXPECT_LT(ratio, 1.0);
}

// Pitt-Peters: the states are advanced by one classical Runge-Kutta step of dpsi = 0.5 deg per time
// step, with the rotor C_T, C_1s, C_1c of the previous step (the computed blade plus the other blade at
// psi + 180 deg from the azimuth record). Asserted: every recorded step reproduces rotor_aero's
// PittPetersInflow::step from the previous recorded state and the recorded forcing (1e-7 relative);
// the station values equal l0 + l1s x sin psi + l1c x cos psi; the skewed wake gives l1c > 0 averaged
// over the revolution (more downwash at the rear); the revolution-average thrust is below the
// planar-wake-only run's.
TEST(ForwardFlightInflow, PittPetersStatesFollowTheComputedRotorLoads) {
  const FlowRun off = planar_wake_run();
  const FlowRun pp = run_flow("ffi-pp", kPittPetersCase, {});
  ASSERT_EQ(off.exit_code, 0) << off.log;
  ASSERT_EQ(pp.exit_code, 0) << pp.log;
  EXPECT_EQ(pp.text("inflow"), "Pitt-Peters");
  const InflowLog log = read_inflow(pp.dir / "inflow.csv");
  ASSERT_EQ(log.rows.size(), static_cast<std::size_t>(kHoverSteps + kRevolution));

  double step_err = 0.0, l1c_mean = 0.0, l1s_mean = 0.0;
  for (std::size_t n = 1; n < log.rows.size(); ++n) {
    const auto& prev = log.rows[n - 1];
    const auto& r = log.rows[n];
    rotor::flow::PittPetersInflow model(Eigen::Vector3d(prev[6], prev[7], prev[8]));
    model.step(0.5 * kDeg, {r[3], r[4], r[5]}, r[2], 0.0);
    const Eigen::Vector3d got(r[6], r[7], r[8]);
    step_err = std::max(step_err, (model.state() - got).norm() / std::max(got.norm(), 1e-6));
    if (n >= static_cast<std::size_t>(kHoverSteps))
      l1c_mean += r[8] / kRevolution, l1s_mean += r[7] / kRevolution;
  }
  const auto [wiring, big] = wiring_error(log);
  const double ratio = pp.number("ct") / off.number("ct");
  std::printf(
      "Pitt-Peters, mu 0.2, 8 deg: C_T %.5f vs %.5f without inflow (ratio %.3f); revolution means "
      "l0 %.5f (end), l1s %.5f, l1c %.5f; RK step error %.2g, station values %.2g of %.3g\n",
      pp.number("ct"), off.number("ct"), ratio, log.rows.back()[6], l1s_mean, l1c_mean, step_err, wiring,
      big);
  EXPECT_LT(step_err, 1e-7);
  EXPECT_LT(wiring, 1e-8 * big);
  EXPECT_GT(l1c_mean, 0.0);
  EXPECT_LT(ratio, 1.0);
}
