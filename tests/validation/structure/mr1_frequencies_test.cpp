// Validation: the MR-1 equivalent uniform blade (data/model_rotor.md) against the measured natural
// frequencies of the hingeless model blade (data/structure/hingeless_model_blade_frequencies.csv, EXP rows),
// plus the sign of the precone, droop and pitch effects. Frequencies are about the steady equilibrium,
// with Coriolis, 40 elements.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "rotor/structure/equilibrium.hpp"
#include "rotor/structure/modal.hpp"
#include "test_support.hpp"

namespace rotor::structure {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

BladeDefinition mr1(double rpm) {
  auto d = rotor::structure::test::mr1_blade(rpm, 40);
  return d;
}

struct Frequencies {
  double flap[3], lag1, torsion1;
};

Frequencies solve(const BladeDefinition& d, PhysicsOptions physics = {}) {
  const BeamModel model(d, physics);
  const EquilibriumResult eq = solve_equilibrium(model);
  EXPECT_EQ(eq.status, Status::kSuccess) << eq.message;
  ModalOptions opt;
  opt.modes = 12;
  const ModalResult r = modal_analysis(model, eq.q, opt);
  EXPECT_EQ(r.status, Status::kSuccess) << r.message;
  return {{r.frequency_hz(ModeKind::kFlap, 1), r.frequency_hz(ModeKind::kFlap, 2),
           r.frequency_hz(ModeKind::kFlap, 3)},
          r.frequency_hz(ModeKind::kLag, 1),
          r.frequency_hz(ModeKind::kTorsion, 1)};
}

TEST(MR1Validation, HingelessBladeFrequenciesMatchMeasurements) {
  const auto rows = test::read_csv(test::shared("data/structure/hingeless_model_blade_frequencies.csv"));
  int compared = 0;
  std::printf("rpm   mode      model    EXP   error%%\n");
  for (const auto& row : rows) {
    if (row[0] != "EXP") continue;
    const double rpm = std::stod(row[1]);
    const Frequencies f = solve(mr1(rpm));
    const double model[5] = {f.flap[0], f.flap[1], f.flap[2], f.lag1, f.torsion1};
    const char* name[5] = {"flap1", "flap2", "flap3", "lag1", "torsion1"};
    const double tol[5] = {0.03, 0.03, 0.03, 0.05, 0.07};
    for (int i = 0; i < 5; ++i) {
      const double exp = std::stod(row[2 + i]);
      const double err = (model[i] - exp) / exp;
      std::printf("%4.0f  %-8s %7.2f %7.2f %+6.2f\n", rpm, name[i], model[i], exp, 100 * err);
      EXPECT_LT(std::abs(err), tol[i]) << name[i] << " at " << rpm << " rpm: " << model[i] << " vs " << exp;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 5);
}

// Without the in-plane softening lag stiffens like flap and comes out about 20 % high at 1000 rpm
// (the seed's 30.06 Hz against 25.09 Hz measured).
TEST(MR1Validation, NoInPlaneSofteningReproducesSeedLagError) {
  PhysicsOptions seed;
  seed.inplane_softening = false;
  const Frequencies f = solve(mr1(1000.0), seed);
  EXPECT_GT(f.lag1, 29.0);
  EXPECT_GT(f.lag1 / 25.09 - 1.0, 0.15);
}

// Collective pitch theta rotates the principal bending axes out of the hub frame while the centrifugal
// softening -m Omega^2 stays on the in-plane coordinate. The weak-axis (flap) mode gains an in-plane
// component sin(theta) and with it part of the softening, and the two bending modes repel through the
// -m Omega^2 sin cos coupling: flap1 goes down, lag1 goes up. The propeller stiffness scales with
// cos 2 theta, so torsion1 goes down.
TEST(MR1Validation, PitchLowersFlapRaisesLagLowersTorsion) {
  const Frequencies base = solve(mr1(1000.0));
  BladeDefinition d = mr1(1000.0);
  d.collective = 10.0 * kDeg;
  const Frequencies f = solve(d);
  std::printf("pitch 10 deg, 1000 rpm: flap1 %.3f (%.3f) lag1 %.3f (%.3f) torsion1 %.3f (%.3f)\n", f.flap[0],
              base.flap[0], f.lag1, base.lag1, f.torsion1, base.torsion1);
  EXPECT_LT(f.flap[0], base.flap[0] - 0.1);
  EXPECT_GT(f.lag1, base.lag1 + 0.1);
  EXPECT_LT(f.torsion1, base.torsion1);
}

// Precone beta_p: flap gains -m Omega^2 sin^2(beta) of softening on the part of the blade that stays
// coned (small here: the soft blade bends back toward the plane of rotation), so flap1 does not rise.
// The bent-back equilibrium has a steady flap curvature w0'', which couples lag bending into torsion
// ((EI_lag - EI_flap) w0'' phi v'', Hodges-Dowell) on this torsionally soft, EI_lag >> EI_flap blade: the
// lag and torsion modes repel, so lag1 falls and torsion1 rises.
TEST(MR1Validation, PreconeLowersLagRaisesTorsion) {
  const Frequencies base = solve(mr1(1000.0));
  BladeDefinition d = mr1(1000.0);
  d.precone = 5.0 * kDeg;
  const Frequencies f = solve(d);
  std::printf("precone 5 deg, 1000 rpm: flap1 %.3f (%.3f) lag1 %.3f (%.3f) torsion1 %.3f (%.3f)\n", f.flap[0],
              base.flap[0], f.lag1, base.lag1, f.torsion1, base.torsion1);
  EXPECT_LE(f.flap[0], base.flap[0]);
  EXPECT_LT(f.lag1, base.lag1 - 0.2);
  EXPECT_GT(f.torsion1, base.torsion1);
}

// Droop outboard of the pitch flexure acts like local negative precone on the outboard blade; the
// frequencies are even in the cone angle, so droop moves them the same way as precone (less, as only the
// outboard part is kinked and by the same angle).
TEST(MR1Validation, DroopActsLikeLocalPrecone) {
  const Frequencies base = solve(mr1(1000.0));
  BladeDefinition d = mr1(1000.0);
  d.droop = 5.0 * kDeg;
  d.droop_radius = 0.2611 + 0.2;
  const Frequencies f = solve(d);
  BladeDefinition c = mr1(1000.0);
  c.precone = 5.0 * kDeg;
  const Frequencies coned = solve(c);
  std::printf("droop 5 deg, 1000 rpm: flap1 %.3f (%.3f) lag1 %.3f (%.3f) torsion1 %.3f (%.3f)\n", f.flap[0],
              base.flap[0], f.lag1, base.lag1, f.torsion1, base.torsion1);
  EXPECT_LE(f.flap[0], base.flap[0]);
  EXPECT_LT(f.lag1, base.lag1 - 0.1);
  EXPECT_GT(f.lag1, coned.lag1);
  EXPECT_GT(f.torsion1, base.torsion1);
}

}  // namespace
}  // namespace rotor::structure
