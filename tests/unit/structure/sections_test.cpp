// Section-level physics: c.g. offset, trapeze, pretwist, the seed's K_GT, table interpolation.

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace rotor::structure {
namespace {

using test::no_coriolis;

constexpr double kTwoPi = 6.283185307179586;

// Torsion-dominated blade: bending made so stiff that the section only twists about the elastic axis.
BladeDefinition torsion_blade(double omega) {
  BladeDefinition d = test::unit_blade(0.2, omega, 12, 1.0);
  auto& p = d.sections.sections[0];
  p.ei_flap = p.ei_lag = 1e7;
  p.gj = 5e-2;
  p.km1 = 0.01;
  p.km2 = 0.06;
  return d;
}

double torsion1(const BladeDefinition& d, PhysicsOptions ph = no_coriolis()) {
  ModalOptions opt;
  opt.modes = 6;
  opt.method = EigenMethod::kSparse;
  const BeamModel model(d, ph);
  return kTwoPi * modal_analysis(model, Eigen::VectorXd::Zero(model.num_dofs()), opt)
                      .frequency_hz(ModeKind::kTorsion, 1);
}

double sq(double x) { return x * x; }

// c.g. ahead of the elastic axis by e_g: the section twists about the e.a. with inertia I_p + m e_g^2
// (parallel axes), and the centrifugal restoring torque grows by m Omega^2 e_g^2 (the c.g. swings out of
// the plane of the e.a. and the radial line). With rigid bending both are exact.
TEST(Sections, CgOffsetAddsParallelAxisInertiaAndCentrifugalTorque) {
  const double eg = 0.03;
  BladeDefinition a = torsion_blade(0.0), b = torsion_blade(0.0);
  b.sections.sections[0].cg_offset = eg;
  const auto& p = a.sections.sections[0];
  const double ip = p.polar_inertia(), ip_ea = ip + p.mass * eg * eg;
  EXPECT_NEAR(sq(torsion1(b)) / sq(torsion1(a)), ip / ip_ea, 2e-5);

  const double omega = 6.0;
  BladeDefinition r = torsion_blade(omega);
  r.sections.sections[0].cg_offset = eg;
  const double expected = sq(torsion1(b)) + sq(omega) * p.mass * (sq(p.km2) - sq(p.km1) + eg * eg) / ip_ea;
  EXPECT_NEAR(sq(torsion1(r)) / expected, 1.0, 2e-5);
}

// The seed's K_GT = (Omega^2 l / 6) rho J [[2, 1], [1, 2]] with rho J = I_p shifts omega_T^2 by exactly
// Omega^2 and ignores pitch; the correct propeller term shifts by Omega^2 cos 2theta dk2 / (k1^2 + k2^2).
TEST(Sections, SeedTwistTermShiftsTorsionByOmegaSquared) {
  PhysicsOptions seed = no_coriolis();
  seed.torsion_term = TorsionCentrifugalTerm::kSeedKGT;
  const double w0 = torsion1(torsion_blade(0.0), seed);
  BladeDefinition pitched = torsion_blade(6.0);
  pitched.collective = 0.4;
  EXPECT_NEAR(sq(torsion1(torsion_blade(6.0), seed)) - sq(w0), 36.0, 1e-6 * sq(w0));
  EXPECT_NEAR(sq(torsion1(pitched, seed)) - sq(w0), 36.0, 1e-6 * sq(w0));
  PhysicsOptions none = no_coriolis();
  none.torsion_term = TorsionCentrifugalTerm::kNone;
  EXPECT_NEAR(torsion1(torsion_blade(6.0), none), w0, 1e-9 * w0);
}

// Trapeze: the tension acting on the polar radius k_A stiffens torsion, more at higher speed.
TEST(Sections, TrapezeStiffensTorsion) {
  BladeDefinition base = torsion_blade(6.0), trapeze = torsion_blade(6.0);
  trapeze.sections.sections[0].ka = 0.05;
  EXPECT_GT(torsion1(trapeze), torsion1(base) * 1.001);
}

// A constant table pretwist is the same as collective pitch of the same amount.
TEST(Sections, UniformPretwistEqualsCollective) {
  BladeDefinition a = test::unit_blade(0.2, 5.0, 10, 4.0), b = a;
  a.collective = 0.25;
  b.sections.sections[0].pretwist = 0.25;
  const ModalResult ra = test::modes_about_undeformed(BeamModel(a, no_coriolis()), 8);
  const ModalResult rb = test::modes_about_undeformed(BeamModel(b, no_coriolis()), 8);
  for (std::size_t i = 0; i < ra.modes.size(); ++i) {
    EXPECT_NEAR(ra.modes[i].frequency_hz / rb.modes[i].frequency_hz, 1.0, 1e-10);
  }
}

// Linear pretwist couples flap and lag at zero collective: a twisted non-rotating cantilever has first
// bending frequencies between the flap-only and lag-only values.
TEST(Sections, LinearPretwistCouplesBending) {
  BladeDefinition d = test::unit_blade(0.0, 0.0, 20, 9.0);
  SectionProperties root = d.sections.sections[0], tip = root;
  root.pretwist = 0.0;
  tip.pretwist = -0.5;
  d.sections = SectionTable{{0.0, 1.0}, {root, tip}};
  const ModalResult r = test::modes_about_undeformed(BeamModel(d, no_coriolis()), 8);
  const double flap_only = 3.51602 / kTwoPi, lag_only = 3.0 * flap_only;
  EXPECT_GT(r.modes[0].frequency_hz, flap_only * 1.0001);
  EXPECT_LT(r.modes[0].frequency_hz, lag_only);
}

TEST(Sections, TableInterpolatesLinearlyAndHoldsEnds) {
  SectionProperties a, b;
  a.mass = 1.0;
  b.mass = 3.0;
  a.ei_flap = b.ei_flap = a.ei_lag = b.ei_lag = a.gj = b.gj = a.ea = b.ea = 1.0;
  a.km2 = b.km2 = 0.1;
  const SectionTable t{{1.0, 2.0}, {a, b}};
  t.validate();
  EXPECT_DOUBLE_EQ(t.at(1.25).mass, 1.5);
  EXPECT_DOUBLE_EQ(t.at(0.5).mass, 1.0);
  EXPECT_DOUBLE_EQ(t.at(7.0).mass, 3.0);
  const SectionTable bad{{2.0, 1.0}, {a, b}};
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace rotor::structure
