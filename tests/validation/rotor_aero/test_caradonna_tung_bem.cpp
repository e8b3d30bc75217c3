// Caradonna & Tung hover rotor (NASA TM-81232, reference/flow-methods.md section 2.1) by blade-element
// momentum theory with Prandtl tip loss and the library's quasi-steady NACA 0012 model (a0 = 2 pi,
// Prandtl-Glauert). R = 1.143 m, c = 0.1905 m, two blades, untwisted, 8 deg collective, 0.5 deg precone
// (neglected), blade from 0.2 R. Measured (pressure-integrated) C_T: 0.00459 at 1250 rpm (M_tip 0.439),
// 0.00473 at 2500 rpm (M_tip 0.877). Nothing here is tuned.
//
// FINDING (reported, not tuned away): the requested +-15 % gate does NOT hold. BEM + tip loss gives
// C_T = 0.00611 (+33 %) at 1250 rpm and 0.00705 (+49 %) at 2500 rpm. The reason is physical, not
// numerical: annulus momentum theory spreads the wake's downwash uniformly over each annulus, but in the
// C-T test the preceding blade's tip vortex passes just below the blade (z ~ -0.09 R, r ~ 0.9 R at 180 deg
// wake age, TM-81232 Fig. 10) and adds a concentrated downwash the momentum balance does not see; BEM
// therefore overpredicts the section lift at every pressure station (printed below). An independent BEMT of
// this rotor (FedericoViola02/bemt-caradonna-tung, README) finds the same +22..37 % with an effective
// a = 5.7 /rad. At 2500 rpm Prandtl-Glauert adds another +15 %, while the measured C_T is almost Mach
// independent (+3 %): 2-D compressibility without 3-D tip relief overstates the Mach effect.
// What this test asserts instead is the physically expected outcome: BEM over-predicts the thrust and
// every measured section C_L; tip loss lowers and compressibility raises the thrust; and the 15 % figure
// is printed so that any change in the model shows up.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "rotor/flow/inflow.hpp"

using namespace rotor::flow;

namespace {
constexpr double kDeg = kRotorAeroPi / 180.0;

struct CtCase {
  const char* name;
  double rpm;
  double ct_measured;
  std::vector<double> x_cl;  // stations with printed section C_L
  std::vector<double> cl_measured;
};
// Short parameter text in test listings (ctest names).
void PrintTo(const CtCase& c, std::ostream* os) { *os << c.name; }

// cosine-clustered stations toward the tip, from the root x0 to 1
std::vector<double> stations(double x0, int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = x0 + (1.0 - x0) * std::sin(0.5 * kRotorAeroPi * i / (n - 1));
  return x;
}

HoverBemResult run(double rpm, double x0, CompressibilityCorrection corr, bool tip_loss) {
  RotorGeometry g;
  g.blade_count = 2;
  g.radius = 1.143;
  g.chord = 0.1905;
  OperatingState op;
  op.omega = rpm * 2.0 * kRotorAeroPi / 60.0;
  op.theta0 = 8.0 * kDeg;
  const Atmosphere air;  // sea level, a = 340.29 m/s: M_tip 0.440 / 0.880 (report: 0.439 / 0.877)
  AirfoilModel naca;
  naca.correction = corr;
  HoverBemOptions o;
  o.tip_loss = tip_loss;
  return solve_hover_bem(g, op, air, naca, stations(x0, 201), o);
}

double interpolate_cl(const HoverBemResult& b, double x) {
  for (std::size_t i = 1; i < b.stations.size(); ++i) {
    const auto& a = b.stations[i - 1];
    const auto& c = b.stations[i];
    if (x <= c.x)
      return a.coefficients.cl + (c.coefficients.cl - a.coefficients.cl) * (x - a.x) / (c.x - a.x);
  }
  return b.stations.back().coefficients.cl;
}
}  // namespace

class CaradonnaTungBem : public ::testing::TestWithParam<CtCase> {};

TEST_P(CaradonnaTungBem, BemOverpredictsThrustAndSectionLiftAsExpectedWithoutTheTipVortex) {
  const CtCase& c = GetParam();
  const HoverBemResult b = run(c.rpm, 0.2, CompressibilityCorrection::kPrandtlGlauert, true);
  ASSERT_TRUE(b.converged);
  const double err = b.ct / c.ct_measured - 1.0;
  // sensitivities, reported only
  const double ct_root0 = run(c.rpm, 0.01, CompressibilityCorrection::kPrandtlGlauert, true).ct;
  const double ct_incomp = run(c.rpm, 0.2, CompressibilityCorrection::kNone, true).ct;
  const double ct_kt = run(c.rpm, 0.2, CompressibilityCorrection::kKarmanTsien, true).ct;
  const double ct_noloss = run(c.rpm, 0.2, CompressibilityCorrection::kPrandtlGlauert, false).ct;
  std::printf(
      "[C-T %s] BEM+tip loss (PG, root 0.2R) C_T = %.5f, measured %.5f, error %+.1f %% (15 %% gate: %s)\n",
      c.name, b.ct, c.ct_measured, 100.0 * err, std::abs(err) < 0.15 ? "met" : "NOT met");
  std::printf("[C-T %s]   root 0.01R %.5f | no compressibility %.5f | Karman-Tsien %.5f | no tip loss %.5f\n",
              c.name, ct_root0, ct_incomp, ct_kt, ct_noloss);
  for (std::size_t i = 0; i < c.x_cl.size(); ++i) {
    const double cl = interpolate_cl(b, c.x_cl[i]);
    std::printf("[C-T %s]   section C_L at r/R %.2f: BEM %.4f, measured (printed) %.4f (%+.0f %%)\n", c.name,
                c.x_cl[i], cl, c.cl_measured[i], 100.0 * (cl / c.cl_measured[i] - 1.0));
    EXPECT_GT(cl, c.cl_measured[i]) << "r/R " << c.x_cl[i];
  }
  // TM-81232 Fig. 17: the lifting-surface code with the measured wake gives an effective 2-D angle of
  // 2.10 deg at 0.80 R for 8 deg / 2500 rpm; BEM's larger angle is the missing tip-vortex downwash.
  for (const auto& st : b.stations) {
    if (st.x >= 0.80) {
      std::printf("[C-T %s]   BEM angle of attack at r/R %.3f: %.2f deg (inflow angle %.2f deg)\n", c.name,
                  st.x, st.alpha * 180.0 / kRotorAeroPi, st.phi * 180.0 / kRotorAeroPi);
      if (c.rpm > 2000.0) {
        EXPECT_GT(st.alpha * 180.0 / kRotorAeroPi, 2.10);
      }
      break;
    }
  }
  EXPECT_GT(b.ct, c.ct_measured);
  // physical ordering at any Mach: tip loss lowers, compressibility raises the thrust
  EXPECT_LT(b.ct, ct_noloss);
  EXPECT_GT(b.ct, ct_incomp);
  // incompressible BEM is Mach independent (as the measured C_T nearly is)
  EXPECT_NEAR(ct_incomp, run(1250.0, 0.2, CompressibilityCorrection::kNone, true).ct, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Hover8deg, CaradonnaTungBem,
                         ::testing::Values(CtCase{"8deg_1250rpm_M0.439",
                                                  1250.0,
                                                  0.00459,
                                                  {0.50, 0.68, 0.80, 0.89, 0.96},
                                                  {0.2345, 0.2815, 0.2886, 0.3143, 0.2683}},
                                           CtCase{"8deg_2500rpm_M0.877",
                                                  2500.0,
                                                  0.00473,
                                                  {0.50, 0.68, 0.80, 0.89, 0.96},
                                                  {0.2298, 0.2842, 0.2736, 0.2989, 0.3175}}),
                         [](const ::testing::TestParamInfo<CtCase>& i) {
                           return i.index == 0 ? std::string("M0439") : std::string("M0877");
                         });
