// The azimuth record of one blade's loads and the rotor loads of identical blades built from it
// (flow_inflow.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flow_inflow.hpp"

using rotor::flow::BladeLoadIntegrals;
using rotor::flow_driver::AzimuthLoads;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kStep = 0.5 * kPi / 180.0;
}  // namespace

TEST(AzimuthLoads, KeepsTheLatestLoadsPerAzimuth) {
  AzimuthLoads rec(kStep);
  EXPECT_TRUE(rec.empty());
  const BladeLoadIntegrals fallback{-1.0, 0.0, 0.0};
  EXPECT_EQ(rec.at(1.0, fallback).thrust, -1.0);
  rec.record(1.0, {10.0, 1.0, 2.0});
  EXPECT_FALSE(rec.empty());
  EXPECT_EQ(rec.at(1.0 + 0.4 * kStep, fallback).thrust, 10.0);  // same bin
  EXPECT_EQ(rec.at(1.0 + 2 * kPi, fallback).thrust, 10.0);      // next revolution
  EXPECT_EQ(rec.at(1.0 + 1.2 * kStep, fallback).thrust, -1.0);  // not passed
  rec.record(1.0 + 4 * kPi, {20.0, 1.0, 2.0});
  EXPECT_EQ(rec.at(1.0, fallback).thrust, 20.0);
}

// Two blades at psi and psi + 180 deg: the rotor thrust is the sum, and the first-harmonic moments are
// those of a disc loaded more at the azimuth of the more loaded blade.
TEST(AzimuthLoads, RotorLoadsOfIdenticalBlades) {
  rotor::flow_driver::RotorSetup r;
  r.blades = 2, r.radius_m = 1.0, r.rho_inf = 1.0, r.omega_rad_s = 1.0;
  AzimuthLoads rec(kStep);
  rec.record(kPi, {2.0, 0.0, 1.0});  // blade passed the front (psi 180 deg) lightly loaded
  const auto L = rotor::flow_driver::rotor_loads_of(r, rec, 0.0, {4.0, 0.0, 3.0});  // now at the rear
  EXPECT_NEAR(L.thrust, 6.0, 1e-12);
  EXPECT_NEAR(L.ct, 6.0 / kPi, 1e-12);
  EXPECT_NEAR(L.c1c, (3.0 - 1.0) / kPi, 1e-12);  // more thrust at the rear: C_1c > 0
  EXPECT_NEAR(L.c1s, 0.0, 1e-12);
}

TEST(InflowHarmonics, LinearInRadiusAndFirstHarmonicInAzimuth) {
  const rotor::flow_driver::InflowHarmonics h{0.05, -0.02, 0.04};
  EXPECT_DOUBLE_EQ(h.at(0.0, 1.0), 0.05);
  EXPECT_NEAR(h.at(0.5, 0.0), 0.05 + 0.02, 1e-15);
  EXPECT_NEAR(h.at(0.5, kPi / 2), 0.05 - 0.01, 1e-15);
  EXPECT_NEAR(h.at(1.0, kPi), 0.05 - 0.04, 1e-15);
}

// Drees drives the inflow with the mean thrust of the last revolution of steps; steps of the spin-up
// (rotor below full speed) must not enter it, or the first forward revolution would be driven partly by
// the lighter thrust of the hover start.
TEST(RotorInflow, DreesMeanHoldsOnlyStepsAtFullSpeed) {
  rotor::flow_driver::RotorSetup r;
  r.blades = 2, r.radius_m = 1.0, r.rho_inf = 1.0, r.omega_rad_s = 1.0, r.dpsi_rad = 90.0 * kPi / 180.0;
  r.inflow = rotor::flow_driver::InflowModel::kDrees;
  rotor::flow_driver::RotorInflow inflow(r);
  AzimuthLoads rec(r.dpsi_rad);
  const auto drive = [&](double thrust, bool at_speed) {
    rec.record(0.0, {thrust, 0.0, 0.0});
    inflow.advance(rec, 0.0, {thrust, 0.0, 0.0}, 0.0, 0.0, at_speed);
    return inflow.forcing().thrust;
  };
  drive(0.1, false);
  drive(0.2, false);
  EXPECT_NEAR(drive(0.3, false), 2 * 0.3, 1e-12);             // in the spin-up only the latest step
  EXPECT_NEAR(drive(1.0, true), 2 * (0.3 + 1.0) / 2, 1e-12);  // the last spin-up step, then full speed
  drive(1.0, true);
  drive(1.0, true);
  EXPECT_NEAR(drive(1.0, true), 2 * 1.0, 1e-12);  // a revolution (4 steps) at full speed
  EXPECT_GT(inflow.harmonics().l0, 0.0);          // hover momentum inflow from that thrust
}
