// Moment trim (rotor/flow/trim.hpp): the revolution harmonics, the blade-element sensitivity against the
// closed-form rigid-blade result, and the controller's iteration on a plant it does not model exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rotor/flow/trim.hpp"

using namespace rotor::flow;

namespace {

constexpr double kDeg = kRotorAeroPi / 180.0;

TEST(Trim, RevolutionLoadsAreTheMeanThrustAndTheFirstFlapHarmonics) {
  const int n = 36;
  std::vector<double> psi(n), thrust(n), moment(n);
  for (int m = 0; m < n; ++m) {
    psi[m] = 2 * kRotorAeroPi * m / n;
    thrust[m] = 100.0 + 20.0 * std::sin(psi[m]) + 5.0 * std::cos(3 * psi[m]);
    moment[m] = 60.0 + 3.0 * std::cos(psi[m]) - 4.0 * std::sin(psi[m]) + 2.0 * std::cos(2 * psi[m]);
  }
  const TrimLoads l = revolution_trim_loads(psi, thrust, moment, 4);
  EXPECT_NEAR(l.thrust, 400.0, 1e-9);  // four blades of 100 N mean; the harmonics average out
  EXPECT_NEAR(l.flap_1c, 3.0, 1e-12);
  EXPECT_NEAR(l.flap_1s, -4.0, 1e-12);
  EXPECT_THROW(revolution_trim_loads(psi, thrust, std::vector<double>(n - 1), 4), std::invalid_argument);
}

// Rigid blade, no inflow, linear incompressible lift dL = 1/2 rho c a U_T^2 dtheta with
// U_T = Omega R (x + mu sin psi): per blade, with K = 1/2 rho c a (Omega R)^2 R,
//   dT/dtheta0 = N_b K (1/3 + mu^2/2), dT/dtheta1s = N_b K mu/2, dT/dtheta1c = 0,
//   dM1c/dtheta1c = K R (1/4 + mu^2/8), dM1s/dtheta1s = K R (1/4 + 3 mu^2/8), dM1s/dtheta0 = K R 2 mu/3,
// the other three zero. The blade-element model adds the cyclic's pitch-rate lift (c / 2r relative),
// made small here by a narrow chord (c / R = 0.01), and its stall, drag and reverse flow, which small
// angles and no inflow keep out.
// The narrow three-bladed rotor of the closed-form tests: R 2 m, c / R 0.01, M_tip 0.12, incompressible
// lift, stations from the hub to the tip.
struct NarrowRotor {
  RotorGeometry g;
  OperatingState op;
  AirfoilModel a;
  Atmosphere air;
  std::vector<double> x;
  NarrowRotor() {
    g.blade_count = 3;
    g.radius = 2.0;
    g.chord = 0.02;
    op.omega = 20.0;
    a.correction = CompressibilityCorrection::kNone;
    for (int i = 0; i <= 400; ++i) x.push_back(i / 400.0);
  }
};

TEST(Trim, BladeElementSensitivityMatchesTheClosedFormOfARigidBlade) {
  NarrowRotor rotor;
  rotor.op.mu = 0.2;
  const auto& [g, op, a, air, x] = rotor;
  const TrimJacobian j = blade_element_trim_jacobian(g, op, air, a, x, 0.0, {1 * kDeg, 0.0, 0.0});
  const double mu = op.mu, tip = op.omega * g.radius;
  const double K = 0.5 * air.density * g.chord * a.lift_slope * tip * tip * g.radius;
  const double Nb = g.blade_count, R = g.radius;
  const double expected[3][3] = {{Nb * K * (1.0 / 3 + mu * mu / 2), 0.0, Nb * K * mu / 2},
                                 {0.0, K * R * (0.25 + mu * mu / 8), 0.0},
                                 {K * R * 2 * mu / 3, 0.0, K * R * (0.25 + 3 * mu * mu / 8)}};
  for (int row = 0; row < 3; ++row) {
    const double scale = std::abs(expected[row][row]);
    for (int col = 0; col < 3; ++col)
      EXPECT_NEAR(j[row][col], expected[row][col], 0.01 * scale)
          << "row " << row << ", column " << col << ": " << j[row][col] << " vs " << expected[row][col];
  }
}

// A blade flapping about a hinge at the hub (e = 0) with flap frequency nu, in hover without inflow:
// with k = nu^2 - 1 and q = gamma / 8 (Lock number gamma = rho a c R^4 / I_beta) the first harmonics
// balance as k beta_1c = q (theta_1c - beta_1s), k beta_1s = q (theta_1s + beta_1c), and the hub moment
// is I_beta Omega^2 k beta_1. So dM_1/dtheta_1 is the stiff blade's I Omega^2 q turned by
// atan(q / k) and scaled by k / sqrt(k^2 + q^2): a soft blade tilts its tip path instead. Narrow chord
// as above (the cyclic's pitch-rate lift), no drag (it would tilt the lift of a flapping section).
TEST(Trim, FlappingBladeSensitivityMatchesTheClosedFormOfASpringHingedBlade) {
  NarrowRotor rotor;
  rotor.a.cd0 = rotor.a.drag_k = 0.0;
  const auto& [g, op, a, air, x] = rotor;
  const double R = g.radius, gamma = 8.0, nu = 1.15;
  const FlapHinge hinge{0.0, nu, air.density * a.lift_slope * g.chord * std::pow(R, 4) / gamma};
  const TrimJacobian j = blade_element_trim_jacobian(g, op, air, a, x, 0.0, {1 * kDeg, 0.0, 0.0}, 72, hinge);
  const double k = nu * nu - 1.0, q = gamma / 8.0, stiff = hinge.inertia * op.omega * op.omega * q;
  const double scale = stiff * k / (k * k + q * q);
  const double moments[2][2] = {{scale * k, -scale * q}, {scale * q, scale * k}};
  for (int row = 1; row < 3; ++row)
    for (int col = 1; col < 3; ++col)
      EXPECT_NEAR(j[row][col], moments[row - 1][col - 1], 0.01 * std::hypot(scale * k, scale * q))
          << "row " << row << ", column " << col;
  // the tip path tilts: 0.31 of the stiff blade's moment is left, turned by 72 deg
  EXPECT_NEAR(std::atan2(j[2][1], j[1][1]) / kDeg, std::atan(q / k) / kDeg, 0.5);
  // hover: the mean coning leaves the thrust per collective alone, and the cyclic moves no thrust
  const TrimJacobian rigid = blade_element_trim_jacobian(g, op, air, a, x, 0.0, {1 * kDeg, 0.0, 0.0});
  EXPECT_NEAR(j[0][0], rigid[0][0], 0.01 * rigid[0][0]);
  EXPECT_NEAR(j[0][1], 0.0, 1e-3 * rigid[0][0]);
  EXPECT_NEAR(j[0][2], 0.0, 1e-3 * rigid[0][0]);
  EXPECT_THROW(blade_element_trim_loads(g, op, air, a, x, 0.0, {}, 72, FlapHinge{0.0, nu, 0.0}),
               std::invalid_argument);
}

// The model sensitivity of the controller tests, and their settings: thrust 500 N, zero flap moments.
const TrimJacobian kModel = {{{3000.0, 0.0, 400.0}, {0.0, 500.0, 0.0}, {300.0, 0.0, 600.0}}};
TrimSettings plant_settings(double max_change_deg) {
  TrimSettings s;
  s.target = {500.0, 0.0, 0.0};
  s.thrust_tolerance = 0.5;
  s.moment_tolerance = 0.05;
  s.max_change = max_change_deg * kDeg;
  return s;
}

// The loads of plant_settings' target within its tolerances.
void expect_at_target(const TrimLoads& l) {
  EXPECT_NEAR(l.thrust, 500.0, 0.5);
  EXPECT_NEAR(l.flap_1c, 0.0, 0.05);
  EXPECT_NEAR(l.flap_1s, 0.0, 0.05);
}

// Loads of a linear plant: (80 N, 25 N m, -40 N m) at zero controls, plus j times the controls.
auto linear_plant(const TrimJacobian& j) {
  return [j](const TrimControls& c) {
    const double u[3] = {c.theta0, c.theta1c, c.theta1s};
    double l[3] = {80.0, 25.0, -40.0};
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col) l[row] += j[row][col] * u[col];
    return TrimLoads{l[0], l[1], l[2]};
  };
}

// A plant whose slopes are 0.7 of the model's, with a lateral coupling the model does not have (the
// CFD's sensitivity differs in this way): the relaxed Newton iteration still reaches the target, and no
// control moves by more than max_change in one update.
TEST(Trim, ControllerReachesTheTargetOfAPlantItModelsOnlyApproximately) {
  TrimJacobian plant = kModel;
  for (auto& row : plant)
    for (double& v : row) v *= 0.7;
  plant[1][2] = 150.0;  // flap_1c moved by theta1s
  plant[2][1] = -120.0;
  const auto loads_at = linear_plant(plant);
  const TrimSettings s = plant_settings(3);
  TrimController trim(s, kModel, {});
  int updates = 0;
  TrimControls before = trim.controls();
  while (!trim.update(loads_at(trim.controls())) && updates < 30) {
    ++updates;
    const TrimControls& now = trim.controls();
    for (double d : {now.theta0 - before.theta0, now.theta1c - before.theta1c, now.theta1s - before.theta1s})
      EXPECT_LE(std::abs(d), s.max_change * (1 + 1e-12));
    before = now;
  }
  EXPECT_TRUE(trim.converged());
  EXPECT_LT(updates, 15);
  expect_at_target(loads_at(trim.controls()));
  EXPECT_EQ(trim.updates(), updates);
}

// A plant whose cyclic response is turned 60 deg from the model's (as an elastic blade's flapping turns it).
TrimJacobian turned_plant() {
  const double c = std::cos(60 * kDeg), s = std::sin(60 * kDeg);
  return {{{3000.0, 0.0, 400.0}, {0.0, 500.0 * c, -600.0 * s}, {300.0, 500.0 * s, 600.0 * c}}};
}

// measure_sensitivity: three updates step one control each, then Newton with the measured response.
// On a linear plant whose cyclic response is turned 60 deg from the model's (as an elastic blade's
// flapping turns it), the model's sensitivity sends the fixed relaxed iteration round in circles; the
// measured one trims in the first Newton step after the three measuring ones.
TEST(Trim, MeasuredSensitivityTrimsAPlantTheModelGetsWrong) {
  const TrimJacobian plant = turned_plant();
  const auto loads_at = linear_plant(plant);
  TrimSettings set = plant_settings(10);
  set.measure_sensitivity = true;
  TrimSettings fixed = set;
  fixed.measure_sensitivity = false;
  TrimController circling(fixed, kModel, {});
  for (int m = 0; m < 30; ++m) circling.update(loads_at(circling.controls()));
  EXPECT_FALSE(circling.converged()) << "|1 - exp(60i)| = 1: the cyclic error only turns";
  TrimController trim(set, kModel, {});
  int updates = 0;
  while (!trim.update(loads_at(trim.controls())) && updates < 30) ++updates;
  EXPECT_TRUE(trim.converged());
  EXPECT_EQ(updates, 4);  // three measuring steps, one Newton step
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) EXPECT_NEAR(trim.sensitivity()[row][col], plant[row][col], 1e-6);
  const TrimLoads l = loads_at(trim.controls());
  EXPECT_NEAR(l.thrust, 500.0, 0.5);
  EXPECT_NEAR(l.flap_1s, 0.0, 0.05);
}

// secant_update: each Newton step's measured response corrects the sensitivity (Broyden). The turned
// plant, with a thrust response 0.6 of the model's besides (the CFD's against the blade-element model's),
// sends the fixed iteration round in circles; the corrected one trims without measuring.
TEST(Trim, SecantUpdateTrimsAPlantTheModelGetsWrong) {
  TrimJacobian plant = turned_plant();
  for (double& v : plant[0]) v *= 0.6;
  const auto loads_at = linear_plant(plant);
  TrimSettings set = plant_settings(10);
  TrimController fixed(set, kModel, {});
  for (int m = 0; m < 30; ++m) fixed.update(loads_at(fixed.controls()));
  EXPECT_FALSE(fixed.converged());
  set.secant_update = true;
  TrimController trim(set, kModel, {});
  int updates = 0;
  while (!trim.update(loads_at(trim.controls())) && updates < 30) ++updates;
  EXPECT_TRUE(trim.converged());
  EXPECT_LE(updates, 8);
  expect_at_target(loads_at(trim.controls()));
}

// A step whose predicted change of every load is below secant_signal tolerances does not touch the
// sensitivity: near the trim point the judged loads' noise would be all it learnt.
TEST(Trim, SmallStepsLeaveTheSensitivityAlone) {
  const auto loads_at = linear_plant(turned_plant());
  TrimSettings set = plant_settings(10);
  set.secant_update = true;
  set.thrust_tolerance = 25.0;  // the plant's start errors (420 N, 25 and 40 N m) are 17 tolerances or less
  set.moment_tolerance = 2.5;
  TrimController trim(set, kModel, {});
  trim.update(loads_at(trim.controls()));
  trim.update(loads_at(trim.controls()));
  ASSERT_GE(trim.updates(), 2);
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) EXPECT_EQ(trim.sensitivity()[row][col], kModel[row][col]);
  set.moment_tolerance = 1.0;  // the same first step, now 40 tolerances of M_1s
  TrimController learning(set, kModel, {});
  learning.update(loads_at(learning.controls()));
  learning.update(loads_at(learning.controls()));
  EXPECT_NE(learning.sensitivity()[1][1], kModel[1][1]);
}

// A restarted run's controller (TrimController::restore on a fresh one) goes on as the uninterrupted
// one: restored after every update of the measuring trim above, each copy makes the same controls to the
// bit from there on; a state of another trim is refused.
TEST(Trim, RestoredControllerGoesOnAsTheUninterruptedOne) {
  const TrimJacobian plant = turned_plant();
  const auto loads_at = linear_plant(plant);
  TrimSettings set = plant_settings(10);
  set.measure_sensitivity = true;
  set.relaxation = 0.6;  // several Newton steps after the measuring ones
  TrimController whole(set, kModel, {});
  std::vector<TrimController::State> states;
  std::vector<TrimControls> controls;
  for (int m = 0; m < 12 && !whole.converged(); ++m) {
    states.push_back(whole.state());
    whole.update(loads_at(whole.controls()));
    controls.push_back(whole.controls());
  }
  ASSERT_TRUE(whole.converged());
  ASSERT_GT(states.size(), 5u);
  for (std::size_t k = 0; k < states.size(); ++k) {
    TrimController resumed(set, kModel, {});
    resumed.restore(states[k]);
    for (std::size_t m = k; m < states.size(); ++m) {
      resumed.update(loads_at(resumed.controls()));
      EXPECT_EQ(resumed.controls().theta0, controls[m].theta0) << "restored at " << k << ", update " << m;
      EXPECT_EQ(resumed.controls().theta1s, controls[m].theta1s) << "restored at " << k << ", update " << m;
    }
    EXPECT_TRUE(resumed.converged());
  }
  TrimController::State other = states[2];
  other.measured = 3, other.updates = 1;
  TrimController fresh(set, kModel, {});
  EXPECT_THROW(fresh.restore(other), std::invalid_argument);
}

TEST(Trim, SingularSensitivityIsRefused) {
  const TrimJacobian j = {{{3000.0, 0.0, 400.0}, {0.0, 0.0, 0.0}, {300.0, 0.0, 600.0}}};
  EXPECT_THROW(TrimController(TrimSettings{}, j, {}), std::invalid_argument);
}

}  // namespace
