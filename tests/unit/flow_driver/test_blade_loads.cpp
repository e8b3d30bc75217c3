// Whole-blade loads (blade_loads.hpp): blade elements inboard of the root plane, CFD outboard of the
// blend, a linear hand-over between, and loads at arbitrary stations. The CFD and blade-element loads
// are made-up linear functions of r that differ, so that every region shows which model it used.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "blade_loads.hpp"
#include "flow_case.hpp"

using rotor::flow_driver::SpanLoad;
using rotor::flow_driver::WholeBladeLoads;

namespace {

SpanLoad cfd_model(double r) { return {r, 0.0, -2.0 * r, 100.0 * r, 0.5, 0.0, 0.0, 0.1, 0.0, 0.1, 0.0, 0.0}; }
SpanLoad be_model(double r) {
  return {r, 0.0, -3.0 * r, 60.0 * r + 10.0, 0.2, 0.1, 0.0, 0.2, 0.0, 0.2, 0.0, 0.0};
}

/// CFD stations from the root plane 0.4 m to the tip 1.0 m, uneven like a tip-clustered grid.
WholeBladeLoads blade() {
  std::vector<SpanLoad> cfd;
  for (const double r : {0.4, 0.55, 0.7, 0.8, 0.9, 0.95, 1.0}) cfd.push_back(cfd_model(r));
  return WholeBladeLoads(cfd, be_model);
}

}  // namespace

TEST(WholeBladeLoads, BladeElementsOnlyInboardOfTheRootPlane) {
  const auto b = blade();
  for (const double r : {0.1, 0.25, 0.399}) {
    EXPECT_EQ(b.cfd_weight(r), 0.0);
    EXPECT_DOUBLE_EQ(b.at(r).fz, be_model(r).fz) << r;
    EXPECT_DOUBLE_EQ(b.at(r).mx, be_model(r).mx) << r;
  }
}

TEST(WholeBladeLoads, CfdOnlyFromTheSecondStationOut) {
  const auto b = blade();
  EXPECT_DOUBLE_EQ(b.blend_end(), 0.7);
  for (const double r : {0.7, 0.75, 0.85, 0.97, 1.0}) {
    EXPECT_EQ(b.cfd_weight(r), 1.0);
    EXPECT_NEAR(b.at(r).fz, cfd_model(r).fz, 1e-12) << r;  // linear between stations: exact here
    EXPECT_NEAR(b.at(r).fy, cfd_model(r).fy, 1e-12) << r;
  }
}

// Continuity: at the root plane the blend starts from the blade element (no jump from inboard), at its
// end it has become the CFD (no jump to outboard), and it is linear in between.
TEST(WholeBladeLoads, BlendIsContinuousAndLinear) {
  const auto b = blade();
  const double eps = 1e-9;
  EXPECT_NEAR(b.at(0.4 - eps).fz, b.at(0.4 + eps).fz, 1e-6);
  EXPECT_NEAR(b.at(0.4).fz, be_model(0.4).fz, 1e-12);
  EXPECT_NEAR(b.at(0.7 - eps).fz, b.at(0.7 + eps).fz, 1e-6);
  for (const double r : {0.45, 0.55, 0.65}) {
    const double w = (r - 0.4) / 0.3;
    EXPECT_NEAR(b.cfd_weight(r), w, 1e-14);
    EXPECT_NEAR(b.at(r).fz, (1 - w) * be_model(r).fz + w * cfd_model(r).fz, 1e-12) << r;
    EXPECT_NEAR(b.at(r).cl, (1 - w) * 0.2 + w * 0.1, 1e-14) << r;
  }
}

// Arbitrary stations: interpolation between CFD stations is linear in r, the radius is the one asked
// for, and the order of the request is kept.
TEST(WholeBladeLoads, LoadsAtArbitraryStations) {
  std::vector<SpanLoad> cfd;
  for (const double r : {0.4, 0.55, 0.7, 0.8, 0.9, 1.0})
    cfd.push_back({r, 0.0, 0.0, r * r, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0});  // not linear in r
  const WholeBladeLoads b(cfd, be_model);
  const std::vector<double> at{0.93, 0.2, 0.75};
  const auto loads = b.at(at);
  ASSERT_EQ(loads.size(), 3u);
  EXPECT_DOUBLE_EQ(loads[0].r, 0.93);
  EXPECT_NEAR(loads[0].fz, 0.7 * 0.81 + 0.3 * 1.0, 1e-12);  // 0.93 = 0.9 + 0.3 * 0.1
  EXPECT_DOUBLE_EQ(loads[1].fz, be_model(0.2).fz);
  EXPECT_NEAR(loads[2].fz, 0.5 * 0.49 + 0.5 * 0.64, 1e-12);
}

// Integration over stations from the blade root: blade-element stations inboard (no wider apart than
// asked), then the CFD ones; the thrust of a linear fz is exact under the trapezoid rule.
TEST(WholeBladeLoads, StationsAndThrustCoverTheWholeBlade) {
  std::vector<SpanLoad> cfd;
  for (const double r : {0.4, 0.55, 0.7, 1.0}) cfd.push_back(cfd_model(r));
  const WholeBladeLoads b(cfd, cfd_model);  // the same model both sides: no blend effect
  const auto st = b.stations(0.1, 0.07);
  ASSERT_EQ(st.size(), 5u + 4u);  // 0.1 .. 0.34 in 5 steps of 0.06, then the 4 CFD stations
  EXPECT_DOUBLE_EQ(st.front(), 0.1);
  for (std::size_t m = 1; m < st.size(); ++m) EXPECT_GT(st[m], st[m - 1]);
  const auto I = rotor::flow_driver::integrate(b.at(st), 0.0);
  EXPECT_NEAR(I.thrust, 50.0 * (1.0 - 0.01), 1e-12);  // int 100 r dr
  // r fy and r fz are quadratic: the trapezoid rule on these stations, not the exact integral
  double torque = 0.0, flap = 0.0;
  for (std::size_t m = 1; m < st.size(); ++m) {
    const double a = st[m - 1], c = st[m];
    torque += 0.5 * (c - a) * (2 * a * a + 2 * c * c);
    flap += 0.5 * (c - a) * (100 * a * a + 100 * c * c);
  }
  EXPECT_NEAR(I.torque, torque, 1e-12);
  EXPECT_NEAR(I.flap_moment, flap, 1e-10);
}

TEST(WholeBladeLoads, NeedsTwoCfdStations) {
  EXPECT_THROW(WholeBladeLoads({cfd_model(0.5)}, be_model), std::invalid_argument);
}

// The blade-element model of the driver: in hover at the collective the section lifts (+z), drags
// (fy < 0), and an induced downwash lowers its lift.
TEST(WholeBladeLoads, BladeElementOfTheCaseBlade) {
  rotor::flow_driver::RotorSetup r;
  r.radius_m = 1.143, r.chord_m = 0.1905, r.omega_rad_s = 0.52 * 340.29 / 1.143;
  r.geometry.radius = r.radius_m, r.geometry.chord = r.chord_m;
  rotor::flow::OperatingState op;
  op.omega = r.omega_rad_s;
  op.theta0 = 8.0 * std::numbers::pi / 180.0;
  const auto none = rotor::flow_driver::blade_element_of(r, op, 0.0, [](double) { return 0.0; });
  const auto down = rotor::flow_driver::blade_element_of(r, op, 0.0, [](double) { return 0.03; });
  const SpanLoad a = none(0.3), b = down(0.3);
  EXPECT_GT(a.fz, 0.0);
  EXPECT_LT(a.fy, 0.0);
  EXPECT_LT(b.fz, a.fz);
  EXPECT_NEAR(a.cl, 2 * std::numbers::pi * op.theta0 / std::sqrt(1 - std::pow(0.52 * 0.3 / 1.143, 2)), 1e-3);
}
