// Caradonna & Tung hover rotor (NASA TM-81232), 8 deg collective, Tables 17 (1250 rpm) and 25 (2500 rpm):
// is the MEASURED section loading consistent with 8 deg and an attached-flow lift slope, given the inflow
// that the measured loading itself induces in Landgrebe's wake? A check of the data against the wake
// model, not a gate on our solver.
//
// Method (lifting line, units of prescribed_wake.hpp): the bound circulation Gamma/(Omega R^2) =
// 0.5 (c/R) C_l(x) x from the C_l printed in the data files' headers (normalised by Omega r), extended to
// the root x = 0.2 with the 0.50R value scaled linearly in x (C_l held) and to zero at the tip, as a
// piecewise-linear table on a fine grid. Filaments from wake_filaments (8 inboard trailers, tip core
// 0.05 c/R, cut 0), geometry landgrebe_wake(C_T measured, sigma, 2, 0). At each station, on blade 0's line
// p = (x, 0, 0) with the whole wake (blade 0's own included): w = -total(p).z, phi = atan(w / x),
// alpha_eff = 8 deg - phi, implied lift slope C_l / alpha_eff. For comparison the annulus momentum inflow
// lambda_m = sqrt(sigma C_l x / 8) of the same loading, and w_2pi / w: the inflow an attached 2 pi /rad
// section would need, over the wake's.
//
// FINDING: with Landgrebe's inboard vortex sheet (descending at 2.2-2.7 sqrt(C_T/2) per radian, ~10x the
// tip vortex before its first passage) the measured loading implies 5.64 / 5.59 /rad at 0.50 / 0.68R for
// T17 and 6.74 / 6.44 /rad for T25: attached NACA 0012 slopes (2 pi with Prandtl-Glauert 6.4-7.8 /rad,
// less a viscous loss). The wake inflow there is 1.2-1.36x the annulus momentum value. With the sheet
// moving down with the tip vortex instead (the seventh session's model) the slopes were 2.94 and 4.92
// /rad, which had been read as data inconsistent with attached flow: that was the wake model.
//
// Asserted: (1) at 0.50R and 0.68R, away from the tip-vortex passage, the wake inflow lies within 0.8x to
// 1.5x lambda_m (the wake code against momentum theory); (2) there the implied lift slope lies between
// 0.85 x 2 pi and 1.15 x the Prandtl-Glauert slope 2 pi / sqrt(1 - M^2) at the station's Mach number;
// (3) with the sheet moving with the tip vortex, the implied slope at 0.50R is below 4.5 /rad (printed:
// the geometry, not the data, set the old finding). Printed as well: a 2.5x faster tip-vortex descent
// before the first blade passage (k1 *= 2.5), as the measured C-T tip vortex descends faster than
// Landgrebe's there (finiteness asserted only).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "../caradonna_tung_table.hpp"
#include "rotor/config/case_file.hpp"
#include "rotor/flow/prescribed_wake.hpp"

using namespace rotor::flow;

namespace {
namespace fs = std::filesystem;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kRadius = 1.143, kChord = 0.1905;  // m
constexpr double kCOverR = kChord / kRadius;
constexpr double kSigma = 2.0 * kChord / (kPi * kRadius);  // 0.1061
constexpr double kCollective = 8.0 * kDeg;
constexpr double kRoot = 0.2;
const fs::path kTables = fs::path(ROTOR_SHARED_DIR) / "data" / "flow" / "caradonna_tung";

struct PrintedCl {
  std::vector<double> x, cl;
};

/// The stations and section C_L printed in a table's header.
PrintedCl read_printed_cl(const fs::path& path) {
  const rotor::flow_validation::PressureTable t = rotor::flow_validation::read_pressure_table(path);
  return {t.stations, t.cl_printed};
}

/// Gamma/(Omega R^2) = 0.5 (c/R) C_l x at the stations, the root point (0.50R value scaled by x) and zero
/// at the tip, interpolated linearly onto n points from the root to the tip.
void circulation_table(const PrintedCl& m, int n, std::vector<double>& x, std::vector<double>& gamma) {
  const double gamma_first = 0.5 * kCOverR * m.cl.front() * m.x.front();
  std::vector<double> xs{kRoot}, gs{gamma_first * kRoot / m.x.front()};
  for (std::size_t i = 0; i < m.x.size(); ++i) {
    xs.push_back(m.x[i]);
    gs.push_back(0.5 * kCOverR * m.cl[i] * m.x[i]);
  }
  xs.push_back(1.0);
  gs.push_back(0.0);
  x.resize(n);
  gamma.resize(n);
  std::size_t k = 1;
  for (int i = 0; i < n; ++i) {
    x[i] = kRoot + (1.0 - kRoot) * i / (n - 1);
    while (k + 1 < xs.size() && x[i] > xs[k]) ++k;
    const double w = (x[i] - xs[k - 1]) / (xs[k] - xs[k - 1]);
    gamma[i] = (1 - w) * gs[k - 1] + w * gs[k];
  }
}

struct StationResult {
  double x, cl, w, phi, alpha_eff, slope, lambda_m, w_2pi;
};

std::vector<StationResult> implied_slopes(const PrintedCl& m, const HoverWakeGeometry& geo,
                                          bool sheet_descent = true) {
  std::vector<double> x, gamma;
  circulation_table(m, 161, x, gamma);
  TrailerOptions o;
  o.inboard_trailers = 8;
  o.tip_core_radius = 0.05 * kCOverR;
  o.cut_length = 0.0;
  o.sheet_descent = sheet_descent;
  const PrescribedWake wake(geo, wake_filaments(x, gamma, o));
  std::vector<StationResult> out;
  for (std::size_t i = 0; i < m.x.size(); ++i) {
    StationResult s{};
    s.x = m.x[i];
    s.cl = m.cl[i];
    s.w = -wake.total({s.x, 0.0, 0.0}).z();
    s.phi = std::atan(s.w / s.x);
    s.alpha_eff = kCollective - s.phi;
    s.slope = s.cl / s.alpha_eff;
    s.lambda_m = std::sqrt(kSigma * s.cl * s.x / 8.0);
    s.w_2pi = s.x * std::tan(kCollective - s.cl / (2 * kPi));
    out.push_back(s);
  }
  return out;
}

void print(const char* label, const HoverWakeGeometry& g, const std::vector<StationResult>& r) {
  std::printf("[C-T wake inflow %s] Landgrebe A %.3f Lambda %.4f k1 %.5f k2 %.5f\n", label, g.A, g.Lambda,
              g.k1, g.k2);
  std::printf(
      "[C-T wake inflow %s]  r/R    C_l      w     phi[deg] a_eff[deg] Cl/a_eff[/rad] lambda_m  w/lambda_m  "
      "w_2pi/w\n",
      label);
  for (const auto& s : r)
    std::printf(
        "[C-T wake inflow %s]  %.2f  %.4f  %.5f  %6.3f    %6.3f      %6.3f        %.5f   %.3f       %.2f\n",
        label, s.x, s.cl, s.w, s.phi / kDeg, s.alpha_eff / kDeg, s.slope, s.lambda_m, s.w / s.lambda_m,
        s.w_2pi / s.w);
}

struct CtTable {
  const char* name;
  const char* file;
  double ct_measured;
  double tip_mach;
};
void PrintTo(const CtTable& c, std::ostream* os) { *os << c.name; }
}  // namespace

class CaradonnaTungWakeInflow : public ::testing::TestWithParam<CtTable> {};

// A check of the data against the wake model, not a gate on our solver: see the file comment.
TEST_P(CaradonnaTungWakeInflow, MeasuredLoadingImpliesAnAttachedLiftSlopeInLandgrebesWake) {
  const CtTable& c = GetParam();
  const PrintedCl m = read_printed_cl(kTables / c.file);
  ASSERT_EQ(m.cl.size(), 5u);
  const HoverWakeGeometry geo = landgrebe_wake(c.ct_measured, kSigma, 2, 0.0);
  const auto r = implied_slopes(m, geo);
  print((std::string(c.name) + " Landgrebe").c_str(), geo, r);
  for (const auto& s : r) {
    ASSERT_TRUE(std::isfinite(s.w) && std::isfinite(s.slope)) << "r/R " << s.x;
    if (s.x > 0.7) continue;  // 0.50R and 0.68R only: the tip-vortex passage dominates outboard
    // (1) the wake code against annulus momentum theory, away from the tip vortex
    EXPECT_GT(s.w, 0.8 * s.lambda_m) << "r/R " << s.x;
    EXPECT_LT(s.w, 1.5 * s.lambda_m) << "r/R " << s.x;
    // (2) the measured loading and this inflow give an attached-flow lift slope
    const double mach = c.tip_mach * s.x;
    EXPECT_GT(s.slope, 0.85 * 2 * kPi) << "r/R " << s.x;
    EXPECT_LT(s.slope, 1.15 * 2 * kPi / std::sqrt(1 - mach * mach)) << "r/R " << s.x;
  }
}

// (3) The same with the inboard filaments descending with the tip vortex (the earlier model).
TEST_P(CaradonnaTungWakeInflow, SheetMovingWithTheTipVortexImpliesALowLiftSlopeInboard) {
  const CtTable& c = GetParam();
  const PrintedCl m = read_printed_cl(kTables / c.file);
  ASSERT_EQ(m.cl.size(), 5u);
  const HoverWakeGeometry geo = landgrebe_wake(c.ct_measured, kSigma, 2, 0.0);
  const auto r = implied_slopes(m, geo, false);
  print((std::string(c.name) + " sheet with tip").c_str(), geo, r);
  ASSERT_DOUBLE_EQ(r.front().x, 0.50);
  EXPECT_LT(r.front().slope, 4.5);
}

// Sensitivity, printed only: the measured C-T tip vortex descends faster than Landgrebe's before the
// first blade passage.
TEST_P(CaradonnaTungWakeInflow, FasterFirstPassageDescentIsPrinted) {
  const CtTable& c = GetParam();
  const PrintedCl m = read_printed_cl(kTables / c.file);
  ASSERT_EQ(m.cl.size(), 5u);
  HoverWakeGeometry geo = landgrebe_wake(c.ct_measured, kSigma, 2, 0.0);
  geo.k1 *= 2.5;
  const auto r = implied_slopes(m, geo);
  print((std::string(c.name) + " k1x2.5").c_str(), geo, r);
  for (const auto& s : r) {
    EXPECT_TRUE(std::isfinite(s.w)) << "r/R " << s.x;
    EXPECT_TRUE(std::isfinite(s.slope)) << "r/R " << s.x;
  }
}

namespace {
/// The tabulated tip-vortex trajectory of cases/caradonna_tung_8deg_1250rpm_measured_wake.pbtxt (TM-81232
/// Fig. 10) in place of Landgrebe's r and z.
HoverWakeGeometry with_measured_trajectory(HoverWakeGeometry g) {
  const rotor::config::Usage flow_only{false, true, false, false};
  const auto c = rotor::config::load_case_file(
      (fs::path(ROTOR_SOURCE_DIR) / "cases" / "caradonna_tung_8deg_1250rpm_measured_wake.pbtxt").string(),
      &flow_only);
  EXPECT_TRUE(c.ok()) << rotor::config::format_problems(c.problems);
  if (!c.ok()) return g;
  const auto& pw = c.value->flow().inflow().prescribed_wake();
  const auto curve = [](const rotor::config::WakeCurve& t) {
    WakeCurve w;
    for (double a : t.age_deg()) w.age.push_back(a * kDeg);
    w.value.assign(t.value().begin(), t.value().end());
    return w;
  };
  g.radius_table = curve(pw.tip_radius());
  g.z_table = curve(pw.tip_height());
  return g;
}
}  // namespace

// The measured trajectory (the CFD cases' geometry) with the measured loading: at 0.68R and 0.80R, inboard
// of the measured passage (0.904R), the implied lift slope is an attached section's (the bounds of the
// Landgrebe test), so the measured wake and the measured loading agree there without the CFD. Measured:
// T17 6.22 / 5.65 /rad, T25 7.54 / 5.74 /rad. Printed, not asserted: at 0.50R the wake's inflow is 1.41x
// (T17) and 1.55x (T25) the annulus momentum value and implies 8.1 and 12.1 /rad, more than any attached
// section gives; the inboard inflow there is the inboard sheet's (Landgrebe's constants, unverified), and
// the CFD with this wake lifts 0.81-0.82 of the printed C_L at 0.50R.
TEST_P(CaradonnaTungWakeInflow, MeasuredTrajectoryImpliesAnAttachedLiftSlope) {
  const CtTable& c = GetParam();
  const PrintedCl m = read_printed_cl(kTables / c.file);
  ASSERT_EQ(m.cl.size(), 5u);
  const HoverWakeGeometry geo = with_measured_trajectory(landgrebe_wake(c.ct_measured, kSigma, 2, 0.0));
  ASSERT_STREQ(geo.trajectory_source(), "tabulated");
  const auto r = implied_slopes(m, geo);
  print((std::string(c.name) + " measured trajectory").c_str(), geo, r);
  for (const auto& s : r) {
    ASSERT_TRUE(std::isfinite(s.w) && std::isfinite(s.slope)) << "r/R " << s.x;
    if (s.x < 0.6 || s.x > 0.85) continue;
    const double mach = c.tip_mach * s.x;
    EXPECT_GT(s.slope, 0.85 * 2 * kPi) << "r/R " << s.x;
    EXPECT_LT(s.slope, 1.15 * 2 * kPi / std::sqrt(1 - mach * mach)) << "r/R " << s.x;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Hover8deg, CaradonnaTungWakeInflow,
    ::testing::Values(CtTable{"T17", "ct_table17_8deg_1250rpm_M0439.txt", 0.00459, 0.439},
                      CtTable{"T25", "ct_table25_8deg_2500rpm_M0877.txt", 0.00473, 0.877}),
    [](const ::testing::TestParamInfo<CtTable>& i) { return std::string(i.param.name); });
