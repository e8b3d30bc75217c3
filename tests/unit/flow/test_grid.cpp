// Grid generation: topology, validity (positive Jacobian), clustering and the metric identity.
#include <gtest/gtest.h>

#include "rotor/flow/grid.hpp"
#include "rotor/flow/potential_solver.hpp"

using namespace rotor::flow;

TEST(FlowGrid, AirfoilCGridIsValidAndClosed) {
  CGridSpec cs;
  cs.ni = 97; cs.nj = 25; cs.n_wake = 16; cs.far_field = 10.0; cs.wall_spacing = 0.005;
  const Grid g = make_airfoil_grid(naca4("0012"), cs);
  EXPECT_GT(g.min_jacobian_volume(), 0.0);
  // upper and lower TE coincide, wake nodes coincide with their partners
  const Vec3 a = g.x[g.idx(g.i_te_upper(), 0, 0)], b = g.x[g.idx(g.i_te_lower(), 0, 0)];
  EXPECT_LT(norm(a - b), 1e-12);
  for (int i = 0; i < g.n_wake; ++i) {
    EXPECT_EQ(g.jmin[i], JminType::Cut);
    EXPECT_LT(norm(g.x[g.idx(i, 0, 0)] - g.x[g.idx(g.partner[i], 0, 0)]), 1e-12);
  }
  // the trailing-edge pair are wall nodes (Kutta: Gamma = Phi_TE,upper - Phi_TE,lower)
  EXPECT_EQ(g.jmin[g.i_te_upper()], JminType::Wall);
  EXPECT_EQ(g.jmin[g.i_te_lower()], JminType::Wall);
  EXPECT_EQ(g.jmin[g.i_te_upper() + 1], JminType::Wall);
  // chord 1 along -y (LE toward +y), LE at y = pitch_axis
  const Vec3 le = g.x[g.idx(g.ni / 2, 0, 0)];
  EXPECT_NEAR(le.y, 0.25, 1e-12);
  EXPECT_NEAR(a.y, -0.75, 1e-12);
  // first cell height is the requested wall spacing
  EXPECT_NEAR(norm(g.x[g.idx(g.ni / 2, 1, 0)] - le), cs.wall_spacing, 0.3 * cs.wall_spacing);
  // max thickness of a NACA 0012 is 0.12 c
  double zmax = 0;
  for (int i = g.i_te_upper(); i <= g.i_te_lower(); ++i) zmax = std::max(zmax, g.x[g.idx(i, 0, 0)].z);
  EXPECT_NEAR(2 * zmax, 0.12, 0.002);
  // outer boundary at the far-field distance
  EXPECT_NEAR(g.x[g.idx(0, g.nj - 1, 0)].z, cs.far_field, 1e-9);
}

TEST(FlowGrid, PitchRotatesAboutPitchAxis) {
  CGridSpec cs;
  cs.ni = 65; cs.nj = 17; cs.n_wake = 10;
  const double th = 0.1;
  const Grid g0 = make_airfoil_grid(naca4("0012"), cs, 0.0);
  const Grid g1 = make_airfoil_grid(naca4("0012"), cs, th);
  const Vec3 le0 = g0.x[g0.idx(g0.ni / 2, 0, 0)], le1 = g1.x[g1.idx(g1.ni / 2, 0, 0)];
  EXPECT_NEAR(le1.y, le0.y * std::cos(th), 1e-12);
  EXPECT_NEAR(le1.z, le0.y * std::sin(th), 1e-12);  // nose up
}

TEST(FlowGrid, SmoothingKeepsGridValid) {
  CGridSpec cs;
  cs.ni = 97; cs.nj = 25; cs.n_wake = 16; cs.smoothing_iterations = 30;
  const Grid g = make_airfoil_grid(naca4("2412"), cs);
  EXPECT_GT(g.min_jacobian_volume(), 0.0);
}

TEST(FlowGrid, BadInputIsRejected) {
  EXPECT_THROW(naca4("12"), std::invalid_argument);
  EXPECT_THROW(naca4("2012"), std::invalid_argument);  // camber without position
  CGridSpec cs;
  cs.ni = 20; cs.n_wake = 10;
  EXPECT_THROW(make_airfoil_grid(naca4("0012"), cs), std::invalid_argument);
}

TEST(FlowGrid, BladeGridStationsAndTipSlit) {
  BladeGridSpec b;
  b.section.ni = 49; b.section.nj = 13; b.section.n_wake = 8;
  b.nk = 16; b.nk_blade = 10; b.r_root = 1.0; b.r_tip = 6.0; b.r_outer = 9.0; b.tip_spacing = 0.2;
  b.twist = [](double r) { return 0.1 - 0.01 * r; };
  const Grid g = make_blade_grid(naca4("0012"), b);
  ASSERT_EQ(g.nk, 16);
  EXPECT_NEAR(g.station_r[0], 1.0, 1e-12);
  EXPECT_NEAR(g.station_r[g.k_tip], 6.0, 1e-12);
  EXPECT_NEAR(g.station_r[g.nk - 1], 9.0, 1e-9);
  EXPECT_NEAR(g.station_r[g.k_tip] - g.station_r[g.k_tip - 1], 0.2, 1e-6);
  for (int k = 1; k < g.nk; ++k) EXPECT_GT(g.station_r[k], g.station_r[k - 1]);
  // beyond the tip the section is a slit: upper and lower j = 0 nodes coincide
  const int k = g.k_tip + 1, i = g.ni / 4;
  EXPECT_LT(norm(g.x[g.idx(i, 0, k)] - g.x[g.idx(g.partner[i], 0, k)]), 1e-12);
  EXPECT_EQ(g.jmin[g.sidx(i, k)], JminType::Cut);
  EXPECT_EQ(g.jmin[g.sidx(i, g.k_tip)], JminType::Wall);
  // twist is a nose-up rotation of the section about the pitch axis
  const Vec3 le = g.x[g.idx(g.ni / 2, 0, 0)];
  EXPECT_NEAR(std::atan2(le.z, le.y), 0.1 - 0.01 * 1.0, 1e-9);
  // the solver accepts the C-H grid (the tip-slit fold node has no cell and is interpolated)
  EXPECT_NO_THROW(PotentialSolver(g, FrameMotion{}, SolverOptions{}));
}
