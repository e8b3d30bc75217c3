// Inflow models: hover BEM (closed form, ideal twist, tip loss), Glauert momentum and linear inflow
// factors, Pitt-Peters dynamic inflow converging to momentum theory.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rotor/flow/inflow.hpp"
#include "rotor/flow/rotor_loads.hpp"

using namespace rotor::flow;

namespace {
constexpr double kDeg = kRotorAeroPi / 180.0;
constexpr double kPi = kRotorAeroPi;

std::vector<double> stations(double x0, double x1, int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = x0 + (x1 - x0) * i / (n - 1);
  return x;
}

// Linear, incompressible airfoil without stall: the closed-form assumptions.
AirfoilModel linear_airfoil() {
  AirfoilModel a;
  a.correction = CompressibilityCorrection::kNone;
  a.stall_angle = 0.5 * kPi;
  a.cd0 = 0.0;
  a.drag_k = 0.0;
  return a;
}

struct Rotor {
  RotorGeometry g;
  OperatingState op;
  Atmosphere air;
};

Rotor test_rotor(double theta) {
  Rotor r;
  r.g.blade_count = 4;
  r.g.radius = 5.0;
  r.g.chord = 0.3;  // sigma = 0.0764
  r.op.omega = 40.0;
  r.op.theta0 = theta;
  r.op.theta1c = 0.0;
  return r;
}
}  // namespace

TEST(HoverBem, UntwistedNoTipLossReproducesClosedFormInflow) {
  // lambda(x) = sqrt((sigma a/16)^2 + sigma a theta x / 8) - sigma a/16 (Leishman eq. 3.131 with F = 1)
  Rotor r = test_rotor(8 * kDeg);
  const auto xs = stations(0.05, 1.0, 96);
  HoverBemOptions o;
  o.tip_loss = false;
  o.small_angle = true;
  const HoverBemResult b = solve_hover_bem(r.g, r.op, r.air, linear_airfoil(), xs, o);
  ASSERT_TRUE(b.converged);
  const double sa = r.g.local_solidity(0.5) * 2.0 * kPi;
  double ct = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double x = xs[i];
    const double lam = std::sqrt(sa * sa / 256.0 + sa * r.op.theta0 * x / 8.0) - sa / 16.0;
    EXPECT_NEAR(b.stations[i].lambda, lam, 1e-12) << "x " << x;
    if (i > 0) {
      const double xm = xs[i - 1];
      const double lm = std::sqrt(sa * sa / 256.0 + sa * r.op.theta0 * xm / 8.0) - sa / 16.0;
      ct += 0.5 * (4.0 * x * lam * lam + 4.0 * xm * lm * lm) * (x - xm);
    }
  }
  EXPECT_NEAR(b.ct, ct, 1e-12);
  // The full (non-small-angle) element differs only at second order in the inflow angle.
  o.small_angle = false;
  const HoverBemResult full = solve_hover_bem(r.g, r.op, r.air, linear_airfoil(), xs, o);
  EXPECT_NEAR(full.ct / b.ct, 1.0, 0.02);
  EXPECT_NE(full.ct, b.ct);
}

TEST(HoverBem, IdealTwistGivesUniformInflowAndMomentumThrust) {
  // theta(x) = theta_tip / x: uniform lambda = sigma a/16 (sqrt(1 + 32 theta_tip/(sigma a)) - 1), C_T = 2
  // lambda^2
  Rotor r = test_rotor(0.0);
  const double theta_tip = 6 * kDeg;
  r.g.twist = [theta_tip](double x) { return theta_tip / x; };
  const double x0 = 0.2;
  const auto xs = stations(x0, 1.0, 41);
  HoverBemOptions o;
  o.tip_loss = false;
  o.small_angle = true;
  const HoverBemResult b = solve_hover_bem(r.g, r.op, r.air, linear_airfoil(), xs, o);
  ASSERT_TRUE(b.converged);
  const double sa = r.g.local_solidity(0.5) * 2.0 * kPi;
  const double lam = sa / 16.0 * (std::sqrt(1.0 + 32.0 * theta_tip / sa) - 1.0);
  for (const auto& s : b.stations) EXPECT_NEAR(s.lambda, lam, 1e-12) << "x " << s.x;
  EXPECT_NEAR(b.ct, 2.0 * lam * lam * (1.0 - x0 * x0), 1e-12);  // momentum over the annuli x0..1
  // ideal rotor induced power C_P = C_T^1.5/sqrt(2) per unit area (no drag)
  EXPECT_NEAR(b.cp, lam * b.ct, 1e-12);
}

TEST(HoverBem, TipLossLowersThrustAtFixedCollective) {
  Rotor r = test_rotor(8 * kDeg);
  const auto xs = stations(0.1, 1.0, 181);
  const AirfoilModel naca;
  HoverBemOptions o;
  o.tip_loss = false;
  const HoverBemResult no_loss = solve_hover_bem(r.g, r.op, r.air, naca, xs, o);
  o.tip_loss = true;
  const HoverBemResult loss = solve_hover_bem(r.g, r.op, r.air, naca, xs, o);
  ASSERT_TRUE(loss.converged && no_loss.converged);
  EXPECT_LT(loss.ct, no_loss.ct);
  EXPECT_GT(loss.ct, 0.85 * no_loss.ct);  // a few per cent for a 4-blade rotor
  // the loss acts at the tip: F -> 0 at x = 1, the inflow there rises, inboard almost unchanged
  EXPECT_NEAR(loss.stations.back().tip_loss, 0.0, 1e-12);
  EXPECT_NEAR(loss.stations.back().dct_dx, 0.0, 1e-3 * loss.ct);
  EXPECT_GT(loss.stations[170].lambda, no_loss.stations[170].lambda);
  EXPECT_NEAR(loss.stations[20].lambda, no_loss.stations[20].lambda, 1e-4);
  // root loss lowers it further
  o.root_loss = true;
  EXPECT_LT(solve_hover_bem(r.g, r.op, r.air, naca, xs, o).ct, loss.ct);
  // Prandtl factor: fewer blades lose more
  EXPECT_LT(prandtl_loss_factor(2, 0.95, 0.06, true, false), prandtl_loss_factor(4, 0.95, 0.06, true, false));
}

TEST(HoverBem, ClimbReducesThrustAndRejectsForwardFlight) {
  Rotor r = test_rotor(8 * kDeg);
  const auto xs = stations(0.1, 1.0, 91);
  const AirfoilModel naca;
  const double ct0 = solve_hover_bem(r.g, r.op, r.air, naca, xs).ct;
  r.op.climb_ratio = 0.02;
  EXPECT_LT(solve_hover_bem(r.g, r.op, r.air, naca, xs).ct, ct0);
  r.op.mu = 0.1;
  EXPECT_THROW(solve_hover_bem(r.g, r.op, r.air, naca, xs), std::invalid_argument);
}

TEST(MomentumInflow, GlauertLimits) {
  const double ct = 0.008;
  const MomentumInflow h = glauert_inflow(ct, 0.0, 0.0);
  ASSERT_TRUE(h.converged);
  EXPECT_NEAR(h.lambda, std::sqrt(ct / 2.0), 1e-14);
  EXPECT_NEAR(h.wake_skew, 0.0, 1e-15);
  const MomentumInflow f = glauert_inflow(ct, 0.3, 0.02);
  ASSERT_TRUE(f.converged);
  EXPECT_NEAR(f.lambda, 0.02 + ct / (2.0 * std::hypot(0.3, f.lambda)), 1e-14);
  // at high speed the induced inflow tends to C_T / (2 mu)
  EXPECT_NEAR(glauert_inflow(ct, 0.4, 0.0).lambda_i / (ct / 0.8), 1.0, 0.002);
  EXPECT_GT(f.wake_skew, 80 * kDeg);
}

TEST(LinearInflow, FactorsMatchThePublishedFormulas) {
  // hand-evaluated at chi = 60 deg, mu = 0.2, lambda = mu / tan(chi)
  const double chi = 60 * kDeg, mu = 0.2, lam = 0.2 / std::sqrt(3.0);
  EXPECT_NEAR(linear_inflow_factors(LinearInflowModel::kDrees, chi, mu, lam).kx, 0.658949, 1e-6);
  EXPECT_NEAR(linear_inflow_factors(LinearInflowModel::kDrees, chi, mu, lam).ky, -0.4, 1e-15);
  EXPECT_NEAR(linear_inflow_factors(LinearInflowModel::kColeman, chi, mu, lam).kx, 0.577350, 1e-6);
  EXPECT_NEAR(linear_inflow_factors(LinearInflowModel::kPittPeters, chi, mu, lam).kx, 0.850218, 1e-6);
  EXPECT_NEAR(linear_inflow_factors(LinearInflowModel::kWhiteBlake, chi, mu, lam).kx, 1.224745, 1e-6);
  EXPECT_NEAR(linear_inflow_factors(LinearInflowModel::kHowlett, chi, mu, lam).kx, 0.75, 1e-12);
  EXPECT_NEAR(linear_inflow_factors(LinearInflowModel::kPayne, chi, mu, lam).kx, 0.787640, 1e-6);
  // hover: no gradient in any model
  for (auto m : {LinearInflowModel::kColeman, LinearInflowModel::kDrees, LinearInflowModel::kPittPeters,
                 LinearInflowModel::kWhiteBlake, LinearInflowModel::kHowlett, LinearInflowModel::kPayne}) {
    const LinearInflowFactors k = linear_inflow_factors(m, 0.0, 0.0, 0.05);
    EXPECT_EQ(k.kx, 0.0);
    EXPECT_EQ(k.ky, 0.0);
  }
  // Drees in forward flight: more inflow at the rear of the disc (psi = 0), less on the advancing side,
  // and the mean is the momentum value
  const LinearInflow l = linear_inflow(0.008, 0.25, 0.0);
  EXPECT_GT(l.induced(1.0, 0.0), l.induced(1.0, kPi));
  EXPECT_LT(l.induced(1.0, 0.5 * kPi), l.induced(1.0, 1.5 * kPi));
  EXPECT_NEAR(l.induced(0.0, 1.0), l.momentum.lambda_i, 1e-15);
}

TEST(PittPeters, SteadyHoverIsMomentumTheory) {
  PittPetersInflow pp;
  const double ct = 0.006;
  for (int i = 0; i < 3000; ++i) pp.step(0.1, {ct, 0.0, 0.0}, 0.0, 0.0);
  EXPECT_NEAR(pp.state()(0), std::sqrt(ct / 2.0), 1e-10);
  EXPECT_NEAR(pp.state()(1), 0.0, 1e-14);
  EXPECT_NEAR(pp.state()(2), 0.0, 1e-14);
  // a thrust moment toward the rear gives more inflow at the rear: l1c = 2 C_1c / V_m, V_m = 2 l0
  for (int i = 0; i < 3000; ++i) pp.step(0.1, {ct, 0.0, 1e-4}, 0.0, 0.0);
  EXPECT_NEAR(pp.state()(2), 1e-4 / std::sqrt(ct / 2.0), 1e-9);
  EXPECT_GT(pp.state()(2), 0.0);
}

TEST(PittPeters, SteadyForwardFlightIsGlauertWithPittPetersGradient) {
  const double ct = 0.007, mu = 0.2, muz = 0.01;
  PittPetersInflow pp;
  for (int i = 0; i < 4000; ++i) pp.step(0.1, {ct, 0.0, 0.0}, mu, muz);
  const MomentumInflow g = glauert_inflow(ct, mu, muz);
  EXPECT_NEAR(pp.state()(0), g.lambda_i, 1e-10);
  const double kx = linear_inflow_factors(LinearInflowModel::kPittPeters, g.wake_skew, mu, g.lambda).kx;
  EXPECT_NEAR(pp.state()(2) / pp.state()(0), kx, 1e-8);
  EXPECT_NEAR(pp.state()(1), 0.0, 1e-14);
  EXPECT_NEAR(pp.wake_skew(mu, muz), g.wake_skew, 1e-9);
  // the response lags the load: after a step in C_T the mean inflow rises monotonically, time constant
  // of order M11 / (2 V_T) revolutions-fraction, not instantly
  PittPetersInflow s;
  s.set_state(pp.state());
  s.step(0.05, {1.5 * ct, 0.0, 0.0}, mu, muz);
  EXPECT_GT(s.state()(0), pp.state()(0));
  EXPECT_LT(s.state()(0), glauert_inflow(1.5 * ct, mu, muz).lambda_i);
}

TEST(PittPeters, GainMatrixIsMomentumGainAndInvertibleAtAllSkews) {
  const Eigen::Matrix3d l = PittPetersInflow::gain_matrix(0.0, 0.05, 0.1);
  EXPECT_NEAR(l(0, 0), 0.5 / 0.05, 1e-14);
  EXPECT_NEAR(l(1, 1), 2.0 / 0.1, 1e-14);
  for (int i = 0; i <= 90; ++i) {
    const Eigen::Matrix3d s = PittPetersInflow::gain_shape(i * kDeg);
    EXPECT_GT(s.determinant(), 0.5) << i;
  }
  EXPECT_NEAR(PittPetersInflow::apparent_mass()(0, 0), 128.0 / (75.0 * kPi), 1e-15);
}

TEST(PittPeters, CoupledToBladeElementsInHoverMatchesUniformInflowRotor) {
  // Rigid rotor, uniform inflow from Pitt-Peters, thrust from blade elements: at the fixed point
  // lambda0 = sqrt(C_T/2) with C_T the blade-element thrust of that inflow (global momentum balance).
  Rotor r = test_rotor(8 * kDeg);
  const auto xs = stations(0.1, 1.0, 46);
  const AirfoilModel naca;
  PittPetersInflow pp;
  RotorLoads loads;
  for (int i = 0; i < 400; ++i) {
    const double l0 = pp.state()(0);
    loads = blade_element_rotor_loads(r.g, r.op, r.air, naca, xs, 0.0, [l0](double, double) { return l0; });
    pp.step(0.2, loads.forcing(), 0.0, 0.0);
  }
  EXPECT_NEAR(pp.state()(0), std::sqrt(loads.ct / 2.0), 1e-8);
  EXPECT_GT(loads.ct, 0.003);
  EXPECT_NEAR(loads.c1s, 0.0, 1e-12);  // axisymmetric: no first-harmonic forcing
}

TEST(PittPeters, RungeKuttaStepIsFourthOrder) {
  // Hover start-up from a small inflow under constant C_T: the error at psi = 2 rad against a fine
  // reference falls by ~2^4 per halving of the step.
  auto integrate = [](int n) {
    PittPetersInflow pp(PittPetersInflow::State(0.01, 0.0, 0.002));
    for (int i = 0; i < n; ++i) pp.step(2.0 / n, {0.006, 0.0, 1e-4}, 0.05, 0.0);
    return pp.state();
  };
  const PittPetersInflow::State ref = integrate(4096);
  const double e1 = (integrate(8) - ref).norm(), e2 = (integrate(16) - ref).norm();
  const double order = std::log2(e1 / e2);
  EXPECT_GT(order, 3.7);
  EXPECT_LT(order, 4.5);
}
