// Element-level properties: shape functions, quadrature, symmetry, rigid-body modes.

#include "rotor/structure/element.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rotor/structure/beam_model.hpp"
#include "test_support.hpp"

namespace rotor::structure {
namespace {

TEST(Element, GaussRuleIntegratesPolynomialsExactly) {
  for (int n = 1; n <= 6; ++n) {
    const GaussRule r = gauss_rule(n);
    for (int p = 0; p <= 2 * n - 1; ++p) {
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += r.weight[i] * std::pow(r.xi[i], p);
      EXPECT_NEAR(s, 1.0 / (p + 1), 1e-14) << "n " << n << " degree " << p;
    }
  }
}

TEST(Element, HermiteRowsInterpolateNodalValuesAndSlopes) {
  const double l = 0.7;
  const ShapeRows a = shape_rows(0.0, l), b = shape_rows(1.0, l);
  // At node a: v = v_a, v' = theta_z,a; w = w_a, w' = -theta_y,a.
  EXPECT_DOUBLE_EQ(a.v(1), 1.0);
  EXPECT_DOUBLE_EQ(a.dv(5), 1.0);
  EXPECT_DOUBLE_EQ(a.w(2), 1.0);
  EXPECT_DOUBLE_EQ(a.dw(4), -1.0);
  EXPECT_DOUBLE_EQ(b.v(7), 1.0);
  EXPECT_DOUBLE_EQ(b.dv(11), 1.0);
  EXPECT_DOUBLE_EQ(b.dw(10), -1.0);
  // A rigid rotation about z (v = x theta) is reproduced exactly with zero curvature.
  Vector12 q = Vector12::Zero();
  q(5) = q(11) = 0.01;
  q(7) = 0.01 * l;
  for (double xi : {0.2, 0.5, 0.9}) {
    const ShapeRows r = shape_rows(xi, l);
    EXPECT_NEAR(r.v.dot(q), 0.01 * xi * l, 1e-15);
    EXPECT_NEAR(r.ddv.dot(q), 0.0, 1e-13);
  }
}

// A free element at Omega = 0 has exactly six rigid-body modes; M is positive definite, G skew.
TEST(Element, MatricesHaveRigidModesAndSymmetry) {
  BladeDefinition d = test::unit_blade(0.3, 0.0, 1, 2.0);
  d.collective = 0.3;
  d.precone = 0.05;
  auto& p = d.sections.sections[0];
  p.cg_offset = 0.02;
  p.ka = 0.01;
  const BeamModel model(d);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.num_dofs());
  const ElementGeometry g = model.element_geometry(0, q0);
  const auto sec = model.element_sections({g});
  const ElementMatrices em = element_matrices(g, sec[0], model.gauss(), 0.0, model.physics());
  Eigen::SelfAdjointEigenSolver<Matrix12> ek(em.stiffness);
  const double kmax = ek.eigenvalues().cwiseAbs().maxCoeff();
  int zeros = 0;
  for (int i = 0; i < 12; ++i) zeros += std::abs(ek.eigenvalues()[i]) < 1e-10 * kmax;
  EXPECT_EQ(zeros, 6);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix12>(em.mass).eigenvalues().minCoeff(), 0.0);

  const ElementMatrices rot = element_matrices(g, sec[0], model.gauss(), 7.0, model.physics());
  EXPECT_LT((rot.gyroscopic + rot.gyroscopic.transpose()).norm(), 1e-14 * rot.gyroscopic.norm());
  EXPECT_GT(rot.gyroscopic.norm(), 0.0);
  EXPECT_LT((rot.stiffness - rot.stiffness.transpose()).norm(), 1e-12 * rot.stiffness.norm());
}

// Rotating the whole element by a frame leaves the physics unchanged (K_g = G^T K_l G): a pitched element's
// elastic stiffness equals that of an unpitched element with the EI tensor rotated by the pitch.
TEST(Element, PitchRotatesBendingStiffnessTensor) {
  const double th = 0.4;
  BladeDefinition d = test::unit_blade(0.0, 0.0, 1, 9.0);
  d.collective = th;
  const BeamModel pitched(d);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(pitched.num_dofs());
  const ElementGeometry g = pitched.element_geometry(0, q0);
  const ElementMatrices em = element_matrices(g, pitched.element_sections({g})[0], pitched.gauss(), 0.0, {});
  // Tip load in z on the clamped element: the deflection is (EI^-1 tensor) F L^3 / 3 with
  // EI_ww = EI_flap c^2 + EI_lag s^2 etc.
  const Eigen::Matrix<double, 6, 6> kbb = em.stiffness.bottomRightCorner<6, 6>();
  Eigen::Matrix<double, 6, 1> f = Eigen::Matrix<double, 6, 1>::Zero();
  f(2) = 1.0;
  const Eigen::Matrix<double, 6, 1> x = kbb.ldlt().solve(f);
  const double c = std::cos(th), s = std::sin(th);
  Eigen::Matrix2d ei;
  ei << 9.0 * c * c + s * s, (9.0 - 1.0) * s * c, (9.0 - 1.0) * s * c, c * c + 9.0 * s * s;
  const Eigen::Vector2d expect = ei.inverse() * Eigen::Vector2d(0.0, 1.0) / 3.0;
  EXPECT_NEAR(x(1), expect(0), 1e-12);
  EXPECT_NEAR(x(2), expect(1), 1e-12);
}

TEST(Element, InvalidInputNamesTheField) {
  BladeDefinition d = test::unit_blade(0.0, 0.0, 4);
  d.sections.sections[0].gj = -1.0;
  try {
    BeamModel m(d);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gj"), std::string::npos) << e.what();
  }
  d = test::unit_blade(0.0, 0.0, 0);
  EXPECT_THROW(BeamModel{d}, std::invalid_argument);
  d = test::unit_blade(0.5, 0.0, 4);
  d.tip_radius = 0.4;
  EXPECT_THROW(BeamModel{d}, std::invalid_argument);
}

}  // namespace
}  // namespace rotor::structure
