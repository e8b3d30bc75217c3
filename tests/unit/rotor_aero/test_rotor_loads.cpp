// Span and blade integration: trapezoidal rule, coefficient definitions, frame signs of thrust, torque
// and power, first-harmonic moments in forward flight.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rotor/flow/rotor_loads.hpp"

using namespace rotor::flow;

namespace {
constexpr double kDeg = kRotorAeroPi / 180.0;

std::vector<double> stations(double x0, double x1, int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = x0 + (x1 - x0) * i / (n - 1);
  return x;
}

RotorGeometry mr1() {
  RotorGeometry g;
  g.blade_count = 2;
  g.radius = 2.437;
  g.chord = 0.2216;
  return g;
}
}  // namespace

TEST(RotorLoads, TrapezoidIsExactForLinearDataOnArbitraryStations) {
  const std::vector<double> x = {0.1, 0.13, 0.4, 0.41, 0.9, 1.0};
  std::vector<double> y;
  for (double v : x) y.push_back(3.0 - 2.0 * v);
  EXPECT_NEAR(integrate_trapezoid(x, y), (3.0 * 1.0 - 1.0) - (3.0 * 0.1 - 0.01), 1e-14);
  const std::vector<double> bad = {0.1, 0.1, 0.2};
  EXPECT_THROW(integrate_trapezoid(bad, std::vector<double>{1, 2, 3}), std::invalid_argument);
}

TEST(RotorLoads, CoefficientDefinitions) {
  const RotorLoads l = rotor_loads_from_totals(1000.0, 150.0, 100.0, 2.0, 1.2);
  const double ref = 1.2 * kRotorAeroPi * 4.0 * 200.0 * 200.0;
  EXPECT_NEAR(l.ct, 1000.0 / ref, 1e-15);
  EXPECT_NEAR(l.cq, 150.0 / (ref * 2.0), 1e-15);
  EXPECT_NEAR(l.power, 15000.0, 1e-12);
  EXPECT_NEAR(l.cp, l.cq, 1e-15);
}

TEST(RotorLoads, ProfileDragOnlyGivesTheAnalyticTorqueAndNoThrust) {
  // theta = 0, no inflow: alpha = 0, only cd0. Q = N_b int 1/2 rho (Omega r)^2 c cd0 r dr = N_b rho Omega^2 c
  // cd0 R^4/8
  const RotorGeometry g = mr1();
  OperatingState op;
  op.omega = 104.72;
  AirfoilModel a;
  const Atmosphere air;
  const auto xs = stations(0.0, 1.0, 2001);
  const RotorLoads l = blade_element_rotor_loads(g, op, air, a, xs, 0.0, [](double, double) { return 0.0; });
  EXPECT_NEAR(l.thrust, 0.0, 1e-9);
  const double q = 2.0 * air.density * op.omega * op.omega * g.chord * a.cd0 * std::pow(g.radius, 4) / 8.0;
  EXPECT_NEAR(l.torque / q, 1.0, 1e-6);
  EXPECT_GT(l.power, 0.0);  // drag resists rotation: the shaft supplies power
}

TEST(RotorLoads, PositiveCollectiveGivesThrustUpAndMatchesBladeElementTheory) {
  const RotorGeometry g = mr1();
  OperatingState op;
  op.omega = 104.72;
  op.theta0 = 5 * kDeg;
  AirfoilModel a;
  a.correction = CompressibilityCorrection::kNone;
  const Atmosphere air;
  const auto xs = stations(0.0, 1.0, 401);
  const double lam = 0.03;
  const RotorLoads l =
      blade_element_rotor_loads(g, op, air, a, xs, 0.0, [lam](double, double) { return lam; });
  EXPECT_GT(l.thrust, 0.0);
  EXPECT_GT(l.torque, 0.0);
  EXPECT_GT(l.power, 0.0);
  // uniform inflow, small angles: C_T = sigma a / 2 (theta/3 - lambda/2)
  const double sigma = g.local_solidity(0.5);
  EXPECT_NEAR(l.ct / (0.5 * sigma * 2.0 * kRotorAeroPi * (op.theta0 / 3.0 - lam / 2.0)), 1.0, 0.01);
  // negative collective: thrust down
  op.theta0 = -5 * kDeg;
  EXPECT_LT(blade_element_rotor_loads(g, op, air, a, xs, 0.0, [](double, double) { return 0.0; }).thrust,
            0.0);
}

TEST(RotorLoads, ForwardFlightWithoutCyclicRollsTowardTheRetreatingSide) {
  // Without cyclic or flapping, the advancing side carries more lift: C_1s > 0 averaged over the azimuth;
  // the azimuthal mean thrust exceeds hover's by the classical (1 + 3/2 mu^2) factor, less the reverse-flow
  // circle where the lift points down: mean of U_T |U_T| gives 1 + 3/2 mu^2 - 4 mu^3 / (3 pi).
  const RotorGeometry g = mr1();
  OperatingState op;
  op.omega = 83.78;
  op.theta0 = 5 * kDeg;
  AirfoilModel a;
  a.correction = CompressibilityCorrection::kNone;
  a.cd0 = 0.0;
  a.drag_k = 0.0;
  const Atmosphere air;
  const auto xs = stations(0.0, 1.0, 201);
  const auto zero = [](double, double) { return 0.0; };
  const double ct_hover = blade_element_rotor_loads(g, op, air, a, xs, 0.0, zero).ct;
  op.mu = 0.2;
  double ct = 0.0, c1s = 0.0;
  const int n = 72;  // two blades: half a revolution covers every azimuth
  for (int k = 0; k < n; ++k) {
    const RotorLoads l = blade_element_rotor_loads(g, op, air, a, xs, kRotorAeroPi * k / n, zero);
    ct += l.ct / n;
    c1s += l.c1s / n;
  }
  EXPECT_GT(c1s, 0.0);
  const double mu = 0.2;
  EXPECT_NEAR(ct / ct_hover, 1.0 + 1.5 * mu * mu - 4.0 * mu * mu * mu / (3.0 * kRotorAeroPi), 5e-4);
}
