// BladeDynamics: the structure participant's sequence on the MR-1 blade at the hover speed.

#include "rotor/structure/blade_dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rotor/structure/equilibrium.hpp"
#include "rotor/structure/modal.hpp"
#include "test_support.hpp"

namespace rotor::structure {
namespace {

constexpr double kPi = std::numbers::pi;

BladeDefinition mr1() {
  auto d = rotor::structure::test::mr1_blade(1000.0, 8);
  d.collective = 5.0 * kPi / 180.0;
  return d;
}

DynamicsOptions one_degree_steps() {
  DynamicsOptions o;
  o.dt = (2.0 * kPi / mr1().rotor_speed) / 360.0;
  return o;
}

SectionalLoads lift(double fz) { return {{0.2611, 2.437}, {{0, 0, fz}, {0, 0, fz}}, {{0, 0, 0}, {0, 0, 0}}}; }

double tip_w(const BladeDynamics& b) { return b.motion().displacement.back().z(); }

TEST(BladeDynamics, DefaultDampingIsOnePercentAtFlap1AndTorsion1) {
  const BladeDynamics blade(mr1(), {}, one_degree_steps());
  ASSERT_EQ(blade.status(), Status::kSuccess) << blade.message();
  PhysicsOptions plain;
  plain.coriolis = false;
  const ModalResult m = modal_analysis(BeamModel(mr1(), plain), blade.equilibrium());
  EXPECT_NEAR(rayleigh_ratio(blade.damping(), 2 * kPi * m.frequency_hz(ModeKind::kFlap, 1)), 0.01, 1e-12);
  EXPECT_NEAR(rayleigh_ratio(blade.damping(), 2 * kPi * m.frequency_hz(ModeKind::kTorsion, 1)), 0.01, 1e-12);
}

// At rest under constant loads the blade stays put (the static state is a fixed point of the scheme), and
// the linear perturbation agrees with the nonlinear equilibrium under the same load (small deflection).
TEST(BladeDynamics, StaticStartIsAFixedPointAndMatchesNonlinearEquilibrium) {
  BladeDynamics blade(mr1(), {}, one_degree_steps());
  ASSERT_EQ(blade.start_from_static(lift(40.0)), Status::kSuccess);
  const double w0 = tip_w(blade);
  EXPECT_GT(w0, 0.0);  // lift bends the blade up
  for (int i = 0; i < 360; ++i) ASSERT_EQ(blade.step(lift(40.0)), Status::kSuccess);
  EXPECT_NEAR(tip_w(blade), w0, 1e-12);
  const EquilibriumResult nonlinear =
      solve_equilibrium(blade.model(), consistent_nodal_loads(blade.model(), lift(40.0)));
  ASSERT_EQ(nonlinear.status, Status::kSuccess);
  const double w_nl = nonlinear.q[dof_index(blade.model().num_nodes() - 1, kW)];
  EXPECT_NEAR(w0 / w_nl, 1.0, 0.01);
}

// A suddenly applied load overshoots to about twice the static deflection (lightly damped single mode).
TEST(BladeDynamics, SuddenLoadOvershootsToTwiceStatic) {
  BladeDynamics blade(mr1(), {}, one_degree_steps());
  BladeDynamics reference(mr1(), {}, one_degree_steps());
  reference.start_from_static(lift(40.0));
  const double w_static = tip_w(reference) - tip_w(blade);
  double peak = 0.0;
  for (int i = 0; i < 360; ++i) {
    blade.step(lift(40.0));
    peak = std::max(peak, tip_w(blade) - tip_w(reference) + w_static);
  }
  EXPECT_NEAR(peak / w_static, 2.0, 0.1);
}

// Implicit coupling: rewinding to a saved state and stepping again with the same loads is exact.
TEST(BladeDynamics, RestoreRepeatsTheStep) {
  BladeDynamics blade(mr1(), {}, one_degree_steps());
  for (int i = 0; i < 10; ++i) blade.step(lift(10.0 * i));
  const NewmarkState saved = blade.state();
  blade.step(lift(200.0));
  const NodeMotion first = blade.motion();
  blade.restore(saved);
  blade.step(lift(200.0));
  const NodeMotion again = blade.motion();
  for (std::size_t n = 0; n < first.displacement.size(); ++n) {
    EXPECT_EQ(first.displacement[n], again.displacement[n]);
    EXPECT_EQ(first.velocity[n], again.velocity[n]);
  }
  EXPECT_THROW(BladeDynamics(mr1(), {}, DynamicsOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace rotor::structure
