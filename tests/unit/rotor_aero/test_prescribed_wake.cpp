// Prescribed hover wake: the Biot-Savart kernel against closed forms, Landgrebe's geometry against the
// source's formulas, the near-wake subtraction, and the wake of an ideal rotor against momentum theory.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "rotor/flow/prescribed_wake.hpp"

using namespace rotor::flow;
using Eigen::Vector3d;

namespace {
constexpr double kPi = std::numbers::pi;
}

// A straight segment along z from -L to L seen from (h, 0, 0): |v| = Gamma/(4 pi h) 2L/sqrt(L^2 + h^2)
// along +y (right-handed about +z); the Vatistas n = 2 core scales it by h^2/sqrt(rc^4 + h^4).
TEST(BiotSavart, StraightSegmentMatchesClosedForm) {
  const double gamma = 1.7, L = 2.0, h = 0.3;
  const Vector3d v = segment_velocity({0, 0, -L}, {0, 0, L}, {h, 0, 0}, gamma, 0.0);
  const double exact = gamma / (4 * kPi * h) * 2 * L / std::sqrt(L * L + h * h);
  EXPECT_NEAR(v.y(), exact, 1e-14);
  EXPECT_NEAR(v.x(), 0.0, 1e-14);
  EXPECT_NEAR(v.z(), 0.0, 1e-14);
  const double rc = 0.2;
  const Vector3d vc = segment_velocity({0, 0, -L}, {0, 0, L}, {h, 0, 0}, gamma, rc);
  EXPECT_NEAR(vc.y(), exact * h * h / std::sqrt(std::pow(rc, 4) + std::pow(h, 4)), 1e-14);
  // an asymmetric segment: Gamma/(4 pi h) (cos beta1 - cos beta2)
  const Vector3d va = segment_velocity({0, 0, 0.5}, {0, 0, 3.0}, {h, 0, 0}, gamma, 0.0);
  const double ca = -0.5 / std::hypot(0.5, h), cb = -3.0 / std::hypot(3.0, h);
  EXPECT_NEAR(va.y(), gamma / (4 * kPi * h) * (ca - cb), 1e-14);
  // on the line itself: zero (the cored limit)
  EXPECT_EQ(segment_velocity({0, 0, -1}, {0, 0, 1}, {0, 0, 0.5}, gamma, 0.0).norm(), 0.0);
}

// A vortex ring of radius a (counter-clockwise about +z) induces Gamma/(2a) along +z at its centre; a
// polygon of N chords gives Gamma N tan(pi/N) / (2 pi a) exactly.
TEST(BiotSavart, RingCentreVelocity) {
  const double gamma = 2.0, a = 0.8;
  const int n = 720;
  Vector3d v = Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const double t0 = 2 * kPi * i / n, t1 = 2 * kPi * (i + 1) / n;
    v += segment_velocity({a * std::cos(t0), a * std::sin(t0), 0}, {a * std::cos(t1), a * std::sin(t1), 0},
                          Vector3d::Zero(), gamma, 0.0);
  }
  EXPECT_NEAR(v.z(), gamma * n * std::tan(kPi / n) / (2 * kPi * a), 1e-12);
  EXPECT_NEAR(v.z(), gamma / (2 * a), 1e-5 * gamma / (2 * a));
}

// Landgrebe's untwisted-blade constants at the example of cibinjoseph/prescribed_wake landgrebe.m
// (C_T 0.0045, sigma 0.02, 2 blades): A 0.78, Lambda 0.145 + 27 C_T, k1 -0.25 C_T/sigma,
// k2 -1.41 sqrt(C_T/2); r from 1 at age 0 towards A, z continuous at the first blade passage.
TEST(LandgrebeWake, ConstantsAndTrajectory) {
  const auto g = landgrebe_wake(0.0045, 0.02, 2, 0.0);
  EXPECT_DOUBLE_EQ(g.A, 0.78);
  EXPECT_NEAR(g.Lambda, 0.2665, 1e-12);
  EXPECT_NEAR(g.k1, -0.05625, 1e-12);
  EXPECT_NEAR(g.k2, -0.0668816, 1e-6);
  EXPECT_DOUBLE_EQ(g.radius(0.0), 1.0);
  EXPECT_NEAR(g.radius(kPi), 0.78 + 0.22 * std::exp(-0.2665 * kPi), 1e-14);
  EXPECT_NEAR(g.radius(1e3), 0.78, 1e-12);
  EXPECT_NEAR(g.z(kPi), -0.05625 * kPi, 1e-14);
  EXPECT_NEAR(g.z(kPi + 1.0), -0.05625 * kPi - 0.0668816, 1e-6);
  // twist enters k1 as 0.001 theta_tw and k2 as 0.0141 theta_tw (theta_tw in degrees)
  const auto t = landgrebe_wake(0.0045, 0.02, 2, -10.0);
  EXPECT_NEAR(t.k1, -0.25 * (0.225 - 0.01), 1e-12);
  EXPECT_NEAR(t.k2, -(1.41 - 0.141) * std::sqrt(0.00225), 1e-12);
  EXPECT_THROW(landgrebe_wake(0.0, 0.1, 2, 0.0), std::invalid_argument);
  // inboard sheet: -2.2 sqrt(C_T/2) at its root end, -2.7 sqrt(C_T/2) at its tip end, linear in r and age
  EXPECT_NEAR(g.sheet_k_root, -2.2 * std::sqrt(0.00225), 1e-14);
  EXPECT_NEAR(g.sheet_k_tip, -2.7 * std::sqrt(0.00225), 1e-14);
  EXPECT_NEAR(g.sheet_z(0.5, 2.0), 2.0 * -2.45 * std::sqrt(0.00225), 1e-14);
  EXPECT_DOUBLE_EQ(g.sheet_z(0.7, 0.0), 0.0);
}

namespace {
/// The Caradonna-Tung rotor (aspect ratio 6) at its measured C_T with a circulation peaked near the
/// tip; the CFD cut length is given on R (6 chords = 1 R).
PrescribedWake ct_like_wake(int blades, double cut_length, const WakeDiscretisation& d = {},
                            bool sheet_descent = true) {
  std::vector<double> x, gamma;
  for (int i = 0; i <= 40; ++i) {
    x.push_back(0.2 + 0.8 * i / 40.0);
    gamma.push_back(0.01 * x.back() * std::sqrt(std::max(0.0, 1 - std::pow(x.back(), 8))) + 1e-4);
  }
  TrailerOptions o;
  o.tip_core_radius = 0.05 / 6.0;
  o.cut_length = cut_length;
  o.sheet_descent = sheet_descent;
  return PrescribedWake(landgrebe_wake(0.00459, 0.1061, blades, 0.0), wake_filaments(x, gamma, o), d);
}
}  // namespace

// The inboard filaments are the sheet, the tip vortex is not; a sheet filament whose sheet rates equal
// the tip vortex's k1 = k2 induces what the same filament following the tip trajectory does.
TEST(PrescribedWake, SheetFilamentsFollowTheSheetGeometry) {
  const auto w = ct_like_wake(2, 1.0);
  EXPECT_FALSE(w.filaments().front().sheet);
  for (std::size_t i = 1; i < w.filaments().size(); ++i) EXPECT_TRUE(w.filaments()[i].sheet) << i;
  HoverWakeGeometry g = landgrebe_wake(0.00459, 0.1061, 2, 0.0);
  g.k1 = g.k2 = g.sheet_k_root = g.sheet_k_tip = -0.05;
  const WakeFilament tip_like{0.6, -0.004, 0.01, 0.0, false}, sheet{0.6, -0.004, 0.01, 0.0, true};
  const PrescribedWake a(g, {tip_like}), b(g, {sheet});
  for (double x : {0.3, 0.5, 0.8})
    EXPECT_NEAR((a.total({x, 0, 0}) - b.total({x, 0, 0})).norm(), 0.0, 1e-15) << x;
}

// The sheet descends ~10x faster than the tip vortex before its first blade passage: its trailers, of
// the sign opposite to the tip vortex for a circulation growing outboard, lie further below the disc and
// cancel less of the tip vortices' downwash inboard. Against a wake whose sheet moves with the tip
// vortex: more inflow inboard (ratio 1.9 at 0.3R, 1.14 at 0.5R, falling with r to 0.6R), the same within 10 %
// from 0.6R to 0.8R.
TEST(PrescribedWake, FasterSheetRaisesTheInboardDownwash) {
  const auto sheet = ct_like_wake(2, 0.0), with_tip = ct_like_wake(2, 0.0, {}, false);
  double last_ratio = INFINITY;
  for (double x : {0.3, 0.4, 0.5, 0.6, 0.7, 0.8}) {
    const double w_sheet = -sheet.total({x, 0, 0}).z(), w_tip = -with_tip.total({x, 0, 0}).z();
    ASSERT_GT(w_tip, 0.0) << x;
    const double ratio = w_sheet / w_tip;
    if (x <= 0.6) {
      EXPECT_LT(ratio, last_ratio) << x;
    }
    if (x <= 0.5) {
      EXPECT_GT(ratio, 1.1) << x;
    } else {
      EXPECT_NEAR(ratio, 1.0, 0.1) << x;
    }
    last_ratio = ratio;
  }
}

// Total = near + partial (up to the extra vertex at near_age that splits one segment of the near and
// partial parts: 1e-4 of the total); excluding every age of a one-bladed rotor's own wake leaves nothing.
TEST(PrescribedWake, NearWakeSubtraction) {
  const auto two = ct_like_wake(2, 1.0 / 6.0);
  for (double x : {0.5, 0.8, 0.9, 0.96}) {
    const Vector3d p{x, 0, 0};
    EXPECT_LT((two.total(p) - two.near(p) - two.partial(p)).norm(), 1e-4 * two.total(p).norm()) << x;
  }
  const auto one_all = ct_like_wake(1, 1e6);  // near age beyond the wake's end
  for (double x : {0.5, 0.9}) {
    EXPECT_EQ(one_all.partial({x, 0, 0}).norm(), 0.0) << x;
    EXPECT_NEAR((one_all.near({x, 0, 0}) - one_all.total({x, 0, 0})).norm(), 0.0, 1e-15) << x;
  }
}

// Circulation is conserved: the filaments of one blade sum to zero, the tip one carries the peak.
TEST(PrescribedWake, FilamentsConserveCirculation) {
  const auto w = ct_like_wake(2, 1.0);
  double sum = 0.0;
  for (const auto& f : w.filaments()) sum += f.gamma;
  EXPECT_NEAR(sum, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(w.filaments().front().x_release, 1.0);
  EXPECT_GT(w.filaments().front().gamma, 0.0);
  EXPECT_NEAR(w.filaments().front().near_age, 1.0, 1e-15);  // cut 1 R at the tip: 1 rad
}

// The wake of the C-T rotor at its blade: downwash inboard of the preceding tip vortex (which lies at
// r 0.875R, 0.034R below, at age 180 deg by Landgrebe), upwash outboard of it; the partial inflow
// at 0.68-0.96R changes by less than 1 % of its largest value from 20 to 40 turns (truncation).
TEST(PrescribedWake, CaradonnaTungPartialInflowShapeAndTruncation) {
  const auto w20 = ct_like_wake(2, 1.0);
  WakeDiscretisation d40;
  d40.turns = 40;
  const auto w40 = ct_like_wake(2, 1.0, d40);
  double vmax = 0.0, dmax = 0.0;
  for (double x = 0.5; x <= 0.97; x += 0.01) {
    const double v20 = w20.partial({x, 0, 0}).z(), v40 = w40.partial({x, 0, 0}).z();
    vmax = std::max(vmax, std::abs(v20));
    dmax = std::max(dmax, std::abs(v20 - v40));
  }
  EXPECT_LT(dmax, 0.01 * vmax);
  EXPECT_LT(w20.partial({0.80, 0, 0}).z(), 0.0);  // downwash inboard of the vortex
  EXPECT_GT(w20.partial({0.96, 0, 0}).z(), w20.partial({0.80, 0, 0}).z());
}

// An ideal rotor (uniform Gamma, N_b Gamma = 2 pi C_T Omega R^2) with an undistorted helical wake moving
// down at the momentum inflow lambda_h = sqrt(C_T/2): a vortex cylinder of strength C_T / lambda_h,
// giving lambda_h at the disc and 2 lambda_h far below (Joukowski / actuator-disc vortex theory). With
// 4 blades and a wake 60 turns (19 R) long: within 2 % at the disc (r 0.5R midway between blades) and
// within 3 % 5 R below on r 0.3R (the truncation at 19 R accounts for ~0.2 %).
TEST(PrescribedWake, IdealRotorApproachesMomentumTheory) {
  const double ct = 0.005, lh = std::sqrt(ct / 2);
  HoverWakeGeometry g;
  g.A = 1.0;
  g.Lambda = 0.0;
  g.k1 = g.k2 = -lh;
  g.blades = 4;
  const double gamma = 2 * kPi * ct / g.blades;
  const std::vector<WakeFilament> f{{1.0, gamma, 0.0, 0.0}, {0.0, -gamma, 0.0, 0.0}};
  WakeDiscretisation d;
  d.turns = 60;
  d.dpsi = 5.0 * kPi / 180.0;
  const PrescribedWake w(g, f, d);
  const double c = std::cos(kPi / 4), s = std::sin(kPi / 4);
  EXPECT_NEAR(-w.total({0.5 * c, 0.5 * s, 0.0}).z() / lh, 1.0, 0.02);
  EXPECT_NEAR(-w.total({0.3 * c, 0.3 * s, -5.0}).z() / (2 * lh), 1.0, 0.03);
}

// A tabulated curve is piecewise linear between its ages; beyond the last one a radius is held and a
// height continues on its last interval's slope.
TEST(WakeCurve, InterpolatesAndHoldsOrExtends) {
  const WakeCurve c{{0.0, 1.0, 3.0}, {1.0, 0.9, 0.8}};
  EXPECT_DOUBLE_EQ(c.at(0.0, false), 1.0);
  EXPECT_DOUBLE_EQ(c.at(0.5, false), 0.95);
  EXPECT_DOUBLE_EQ(c.at(2.0, true), 0.85);
  EXPECT_DOUBLE_EQ(c.at(3.0, false), 0.8);
  EXPECT_DOUBLE_EQ(c.at(5.0, false), 0.8);
  EXPECT_DOUBLE_EQ(c.at(5.0, true), 0.7);
  HoverWakeGeometry g = landgrebe_wake(0.00459, 0.1061, 2, 0.0);
  EXPECT_STREQ(g.trajectory_source(), "Landgrebe");
  g.z_table = {{0.0, 1.0}, {0.0, -0.03}};
  EXPECT_STREQ(g.trajectory_source(), "tabulated height");
  EXPECT_DOUBLE_EQ(g.z(2.0), -0.06);
  EXPECT_NEAR(g.radius(kPi), 0.78 + 0.22 * std::exp(-g.Lambda * kPi), 1e-14);  // still Landgrebe's
  g.radius_table = c;
  EXPECT_STREQ(g.trajectory_source(), "tabulated");
  EXPECT_DOUBLE_EQ(g.radius(4.0), 0.8);
}

// Landgrebe's own trajectory tabulated every 2.5 deg (the wake's segment length) over four turns gives the
// wake Landgrebe's formulas give: the same filament points up to the table's end, the same linear descent
// beyond, and only the far wake's radius held at the four-turn value (0.7868 R against 0.78 R).
TEST(PrescribedWake, TabulatedLandgrebeTrajectoryInducesLandgrebesInflow) {
  const auto fitted = ct_like_wake(2, 1.0);
  const HoverWakeGeometry& fit = fitted.geometry();
  HoverWakeGeometry g = fit;
  const double step = 2.5 * kPi / 180.0;
  for (int i = 0; i <= 4 * 144; ++i) {
    const double a = i * step;
    g.radius_table.age.push_back(a), g.radius_table.value.push_back(fit.radius(a));
    g.z_table.age.push_back(a), g.z_table.value.push_back(fit.z(a));
  }
  const PrescribedWake tabulated(g, fitted.filaments());
  for (double x : {0.3, 0.5, 0.7, 0.85, 0.9, 0.95}) {
    const double w_fit = -fitted.partial({x, 0, 0}).z(), w_tab = -tabulated.partial({x, 0, 0}).z();
    EXPECT_NEAR(w_tab, w_fit, 0.005 * std::abs(w_fit) + 1e-5) << "r/R " << x;
    // the near wake ends between table points (its age is the cut length over the release radius)
    EXPECT_NEAR(-tabulated.near({x, 0, 0}).z(), -fitted.near({x, 0, 0}).z(), 1e-9) << "r/R " << x;
  }
}
