// BladeDynamics: the structure participant's sequence on the MR-1 blade at the hover speed.

#include "rotor/structure/blade_dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

constexpr double kDeg = kPi / 180.0;

double tip_twist(const BladeDynamics& b) { return b.motion().rotation.back().x(); }

BladeDefinition mr1_at(double collective_deg) {
  BladeDefinition d = mr1();
  d.collective = collective_deg * kDeg;
  return d;
}

// A commanded pitch (set_pitch) turns the whole blade: at rest under constant loads it sits where a blade
// built at that pitch sits (the propeller moment's twist and the pitched axes' flap-lag coupling
// included), and stays there; a sudden pitch change rings and settles there.
TEST(BladeDynamics, CommandedPitchSettlesAtTheEquilibriumOfABladeBuiltAtThatPitch) {
  BladeDynamics built(mr1_at(8.0), {}, one_degree_steps());
  ASSERT_EQ(built.start_from_static(lift(40.0)), Status::kSuccess);
  BladeDynamics pitched(mr1_at(5.0), {}, one_degree_steps());
  ASSERT_EQ(pitched.set_pitch({8.0 * kDeg, 0.0}), Status::kSuccess) << pitched.message();
  EXPECT_EQ(pitched.pitch(), 8.0 * kDeg);
  ASSERT_EQ(pitched.start_from_static(lift(40.0)), Status::kSuccess);
  const NodeMotion a = built.motion(), b = pitched.motion();
  for (std::size_t n = 0; n < a.displacement.size(); ++n) {
    EXPECT_NEAR((b.displacement[n] - a.displacement[n]).norm(), 0.0, 1e-12) << "node " << n;
    EXPECT_NEAR((b.rotation[n] - a.rotation[n]).norm(), 0.0, 1e-12) << "node " << n;
  }
  for (int i = 0; i < 90; ++i) ASSERT_EQ(pitched.step(lift(40.0)), Status::kSuccess);
  EXPECT_NEAR(tip_w(pitched), tip_w(built), 1e-12);
  // 3 deg more pitch: the propeller moment twists the tip further nose down, a clear change that the
  // sudden pitch change has to travel (and the lag deflection follows the pitched axes)
  BladeDynamics start(mr1_at(5.0), {}, one_degree_steps());
  ASSERT_EQ(start.start_from_static(lift(40.0)), Status::kSuccess);
  const double dv = built.motion().displacement.back().y() - start.motion().displacement.back().y();
  const double dtwist = tip_twist(built) - tip_twist(start);
  std::printf("tip lag %+.3e m, twist %+.4f deg at 8 deg against 5 deg pitch\n", dv, dtwist / kDeg);
  EXPECT_LT(dtwist, -0.1 * kDeg);
  DynamicsOptions damped = one_degree_steps();
  damped.damping_ratio = 0.3;  // settle within a few revolutions
  BladeDynamics ring(mr1_at(5.0), {}, damped);
  ASSERT_EQ(ring.start_from_static(lift(40.0)), Status::kSuccess);
  ASSERT_EQ(ring.set_pitch({8.0 * kDeg, 0.0}), Status::kSuccess);
  EXPECT_EQ(tip_twist(ring), tip_twist(start)) << "a pitch change moves nothing by itself";
  double farthest = 0.0;
  for (int i = 0; i < 360 * 6; ++i) {
    ASSERT_EQ(ring.step(lift(40.0)), Status::kSuccess);
    farthest = std::max(farthest, std::abs(tip_twist(ring) - tip_twist(start)));
  }
  EXPECT_GT(farthest, 1.05 * std::abs(dtwist)) << "the sudden change overshoots";
  EXPECT_NEAR(tip_twist(ring), tip_twist(built), 1e-3 * std::abs(dtwist));
  EXPECT_NEAR(ring.motion().displacement.back().y(), built.motion().displacement.back().y(),
              0.01 * std::abs(dv));
}

// The operator at a pitch does not depend on the way there: a state restored into another blade given
// the same pitch makes the same step to the bit (implicit coupling's repeats, restarts).
TEST(BladeDynamics, SamePitchGivesTheSameStepWhateverCameBefore) {
  BladeDynamics a(mr1(), {}, one_degree_steps());
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(a.set_pitch({(5.0 + 0.1 * i) * kDeg, -300.0 * std::sin(0.1 * i)}), Status::kSuccess);
    ASSERT_EQ(a.step(lift(5.0 * i)), Status::kSuccess);
  }
  const NewmarkState saved = a.state();
  ASSERT_EQ(a.set_pitch({7.3 * kDeg, 120.0}), Status::kSuccess);
  ASSERT_EQ(a.step(lift(90.0)), Status::kSuccess);
  BladeDynamics b(mr1(), {}, one_degree_steps());
  b.restore(saved);
  ASSERT_EQ(b.set_pitch({7.3 * kDeg, 120.0}), Status::kSuccess);
  ASSERT_EQ(b.step(lift(90.0)), Status::kSuccess);
  const NodeMotion ma = a.motion(), mb = b.motion();
  for (std::size_t n = 0; n < ma.displacement.size(); ++n) {
    EXPECT_EQ(ma.displacement[n], mb.displacement[n]) << "node " << n;
    EXPECT_EQ(ma.velocity[n], mb.velocity[n]) << "node " << n;
  }
  EXPECT_THROW(b.set_pitch({kPi, 0.0}), std::invalid_argument);
}

// The rigid feathering motion's inertia: a pitch acceleration theta'' twists the blade as the torque
// -I_p theta'' per unit span about the pitch axis would (MR-1: centre of mass on the pitch axis), nose
// down for theta'' > 0. Its size for a 1/rev cyclic of 4 deg at 1000 rpm: theta'' = 4 deg Omega^2.
TEST(BladeDynamics, FeatheringAccelerationTwistsTheBladeLikeItsInertialTorque) {
  const double acceleration = 4.0 * kDeg * std::pow(mr1().rotor_speed, 2);
  BladeDynamics feathering(mr1(), {}, one_degree_steps());
  ASSERT_EQ(feathering.set_pitch({5.0 * kDeg, acceleration}), Status::kSuccess);
  ASSERT_EQ(feathering.start_from_static(lift(0.0)), Status::kSuccess);
  const SectionProperties& sp = mr1().sections.at(1.0);
  const double torque = -sp.polar_inertia() * acceleration;
  BladeDynamics torqued(mr1(), {}, one_degree_steps());
  ASSERT_EQ(torqued.set_pitch({5.0 * kDeg, 0.0}), Status::kSuccess);
  ASSERT_EQ(
      torqued.start_from_static({{0.2611, 2.437}, {{0, 0, 0}, {0, 0, 0}}, {{torque, 0, 0}, {torque, 0, 0}}}),
      Status::kSuccess);
  BladeDynamics at_rest(mr1(), {}, one_degree_steps());
  ASSERT_EQ(at_rest.set_pitch({5.0 * kDeg, 0.0}), Status::kSuccess);
  ASSERT_EQ(at_rest.start_from_static(lift(0.0)), Status::kSuccess);
  const double twist = tip_twist(feathering) - tip_twist(at_rest);
  std::printf("feathering twist at the tip %.4f deg (torque %.3f N m/m)\n", twist / kDeg, torque);
  EXPECT_LT(twist, -0.01 * kDeg);
  EXPECT_NEAR(twist, tip_twist(torqued) - tip_twist(at_rest), 1e-9 * std::abs(twist));
}

}  // namespace
}  // namespace rotor::structure
