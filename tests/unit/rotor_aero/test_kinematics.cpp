// Blade-section kinematics: velocity components and their signs in the hub rotating frame, reverse flow.
#include <gtest/gtest.h>

#include <cmath>

#include "rotor/flow/rotor_kinematics.hpp"

using namespace rotor::flow;

namespace {
constexpr double kDeg = kRotorAeroPi / 180.0;

RotorGeometry mr1() {
  RotorGeometry g;
  g.blade_count = 2;
  g.radius = 2.437;
  g.chord = 0.2216;
  return g;
}
}  // namespace

TEST(RotorKinematics, HoverSectionSeesRotationAndDownwardInflow) {
  const RotorGeometry g = mr1();
  OperatingState op;
  op.omega = 104.72;
  op.theta0 = 5.0 * kDeg;
  const double r = 1.5, vi = 7.0;
  for (double psi : {0.0, 1.0, 3.0, 5.5}) {
    const SectionVelocity v = section_velocity(g, op, r, psi, {}, vi);
    EXPECT_NEAR(v.u_t, op.omega * r, 1e-12);
    EXPECT_NEAR(v.u_p, vi, 1e-12);  // air going down through the disc
    EXPECT_NEAR(v.u_r, 0.0, 1e-12);
    EXPECT_NEAR(v.pitch, 5.0 * kDeg, 1e-15);
    // downwash reduces the angle of attack: phi > 0
    EXPECT_GT(v.inflow_angle(), 0.0);
  }
}

TEST(RotorKinematics, ForwardFlightAdvancingSideAndRadialFlow) {
  const RotorGeometry g = mr1();
  OperatingState op;
  op.omega = 83.78;
  op.mu = 0.25;
  const double vt = op.omega * g.radius, r = 1.2;
  const double pi = kRotorAeroPi;
  // psi = 90 deg advancing: free stream adds to the rotation
  EXPECT_NEAR(section_velocity(g, op, r, 0.5 * pi).u_t, op.omega * r + 0.25 * vt, 1e-9);
  EXPECT_NEAR(section_velocity(g, op, r, 1.5 * pi).u_t, op.omega * r - 0.25 * vt, 1e-9);
  // psi = 0 the blade points downstream: the free stream runs outward along the blade
  EXPECT_NEAR(section_velocity(g, op, r, 0.0).u_r, 0.25 * vt, 1e-9);
  EXPECT_NEAR(section_velocity(g, op, r, pi).u_r, -0.25 * vt, 1e-9);
  // no shaft tilt: nothing through the disc
  EXPECT_NEAR(section_velocity(g, op, r, 0.3).u_p, 0.0, 1e-9);
  // forward shaft tilt makes the free stream pass down through the disc
  op.shaft_tilt = 5.0 * kDeg;
  EXPECT_NEAR(section_velocity(g, op, r, 0.3).u_p, 0.25 * vt * std::sin(5.0 * kDeg), 1e-9);
  EXPECT_GT(op.mu_z(), 0.0);
}

TEST(RotorKinematics, ElasticMotionTermsHaveTheClassicalSigns) {
  RotorGeometry g = mr1();
  OperatingState op;
  op.omega = 83.78;
  op.mu = 0.25;
  op.theta0 = 5.0 * kDeg;
  op.theta1c = 1.0 * kDeg;
  op.theta1s = -2.0 * kDeg;
  const double vt = op.omega * g.radius, r = 1.8;
  SectionMotion m;
  m.flap_rate = 2.0;  // flapping up: the air comes from above (more U_P)
  m.lag_rate = 3.0;   // leading: more tangential speed
  m.elastic_twist = 0.5 * kDeg;
  const double psi = 0.0;
  const SectionVelocity base = section_velocity(g, op, r, psi);
  const SectionVelocity v = section_velocity(g, op, r, psi, m);
  EXPECT_NEAR(v.u_p - base.u_p, 2.0, 1e-12);
  EXPECT_NEAR(v.u_t - base.u_t, 3.0, 1e-12);
  EXPECT_NEAR(v.pitch, (5.0 + 1.0 + 0.5) * kDeg, 1e-14);  // psi = 0: theta0 + theta1c + twist
  EXPECT_NEAR(section_velocity(g, op, r, 0.5 * kRotorAeroPi).pitch, (5.0 - 2.0) * kDeg, 1e-14);
  // coning / flap slope: the outward radial flow at psi = 0 passes down through a blade bent up
  // (U_P ~ mu Omega R beta cos psi, the classical flap-coupling term)
  SectionMotion slope;
  slope.flap_slope = 0.02;
  const SectionVelocity s = section_velocity(g, op, r, psi, slope);
  EXPECT_NEAR(s.u_p, 0.25 * vt * std::sin(0.02), 1e-9);
  g.precone = 0.02;
  EXPECT_NEAR(section_velocity(g, op, r, psi).u_p, s.u_p, 1e-12);
  EXPECT_NEAR(section_velocity(g, op, r, kRotorAeroPi).u_p, -s.u_p, 1e-9);
}

// Precone about the hub centre: the section at span r circles at the hub-plane radius r cos beta_p, and
// the rotor's rotation resolved on the tilted blade axis pitches it nose up at Omega sin beta (beta the
// precone plus the flap slope), on top of the elastic twist rate and the cyclic's rate; without inflow
// the air still meets the coned section edge-on (U_P = 0).
TEST(RotorKinematics, PreconeSlowsTheSectionAndPitchesItAtOmegaSinBeta) {
  RotorGeometry g = mr1();
  OperatingState op;
  op.omega = 104.72;
  const double r = 1.5, bp = 6.0 * kDeg;
  EXPECT_EQ(section_velocity(g, op, r, 0.3).pitch_rate, 0.0);
  g.precone = bp;
  const SectionVelocity v = section_velocity(g, op, r, 0.3);
  EXPECT_NEAR(v.u_t, op.omega * r * std::cos(bp), 1e-12);
  EXPECT_NEAR(v.u_p, 0.0, 1e-12);
  EXPECT_NEAR(v.pitch_rate, op.omega * std::sin(bp), 1e-12);
  SectionMotion m;
  m.flap_slope = 0.02;
  m.twist_rate = 0.7;
  EXPECT_NEAR(section_velocity(g, op, r, 0.3, m).pitch_rate, op.omega * std::sin(bp + 0.02) + 0.7, 1e-12);
  // the cyclic pitch turns with the azimuth: d/dt (theta1c cos psi + theta1s sin psi) at psi_dot = Omega
  op.theta1c = 2.0 * kDeg, op.theta1s = -1.0 * kDeg;
  const double psi = 0.3, h = 1e-6;
  const double cyclic_rate =
      op.omega * (blade_pitch(g, op, r / g.radius, psi + h) - blade_pitch(g, op, r / g.radius, psi - h)) /
      (2 * h);
  EXPECT_NEAR(section_velocity(g, op, r, psi, m).pitch_rate - (op.omega * std::sin(bp + 0.02) + 0.7),
              cyclic_rate, 1e-8);
}

TEST(RotorKinematics, ReverseFlowRegionAtMu025IsTheRetreatingSideCircle) {
  const RotorGeometry g = mr1();
  OperatingState op;
  op.omega = 83.78;
  op.mu = 0.25;
  int n_reverse = 0;
  double x_max = 0.0;
  for (int j = 0; j < 360; ++j) {
    const double psi = (j + 0.5) * kRotorAeroPi / 180.0;
    for (int i = 1; i <= 100; ++i) {
      const double x = i / 100.0;
      const bool rev = in_reverse_flow(op, x, psi);
      // the section velocity agrees with the region test
      EXPECT_EQ(section_velocity(g, op, x * g.radius, psi).reverse_flow(), rev);
      const bool expected = std::sin(psi) < 0.0 && x < 0.25 * std::abs(std::sin(psi));
      EXPECT_EQ(rev, expected) << "x " << x << " psi " << psi;
      if (rev) {
        ++n_reverse;
        x_max = std::max(x_max, x);
        EXPECT_GT(psi, kRotorAeroPi);  // only on the retreating side (180..360 deg)
      }
    }
  }
  EXPECT_GT(n_reverse, 0);
  EXPECT_NEAR(x_max, 0.24, 1e-12);  // the circle of diameter mu reaches x = mu at psi = 270 deg
  EXPECT_TRUE(in_reverse_flow(op, 0.2, 1.5 * kRotorAeroPi));
  EXPECT_FALSE(in_reverse_flow(op, 0.26, 1.5 * kRotorAeroPi));
}
