#include <gtest/gtest.h>

#include <cmath>

#include "rotor/coupling/acceleration.hpp"

using namespace rotor::coupling;

namespace {

// A linear fixed-point map with contraction factor a (|a| > 1 diverges without relaxation):
// S(x) = b + a x, fixed point x* = b / (1 - a).
std::vector<double> apply(const std::vector<double>& x, double a, const std::vector<double>& b) {
  std::vector<double> y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = b[i] + a * x[i];
  return y;
}

int iterations_to_converge(Acceleration& acc, double a, double tol) {
  const std::vector<double> b = {1.0, -2.0, 0.5};
  std::vector<double> x(3, 0.0);
  ConvergenceMeasure m{0, tol};
  for (int k = 1; k <= 500; ++k) {
    const auto xt = apply(x, a, b);
    if (m.evaluate(x, xt).converged) return k;
    x = acc.next(x, xt);
  }
  return 1000;
}

}  // namespace

TEST(Acceleration, ConstantRelaxationConvergesToTheFixedPoint) {
  const double a = -1.5;  // plain iteration diverges: |a| > 1
  ConstantRelaxation acc(0.3);
  const std::vector<double> b = {1.0, -2.0, 0.5};
  std::vector<double> x(3, 0.0);
  for (int k = 0; k < 200; ++k) x = acc.next(x, apply(x, a, b));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(x[i], b[i] / (1 - a), 1e-12);
}

TEST(Acceleration, AitkenNeedsFewerIterationsThanConstantRelaxation) {
  ConstantRelaxation constant(0.3);
  AitkenRelaxation aitken(0.3);
  const int n_constant = iterations_to_converge(constant, -1.5, 1e-10);
  const int n_aitken = iterations_to_converge(aitken, -1.5, 1e-10);
  EXPECT_LT(n_constant, 500);
  // For a scalar-linear map Aitken finds the optimal factor after two iterations.
  EXPECT_LE(n_aitken, 4);
  EXPECT_LT(n_aitken, n_constant);
}

TEST(Acceleration, AitkenResetRestoresTheInitialFactor) {
  AitkenRelaxation aitken(0.3);
  std::vector<double> x = {0.0}, b = {1.0};
  x = aitken.next(x, apply(x, -1.5, b));
  x = aitken.next(x, apply(x, -1.5, b));
  EXPECT_NEAR(aitken.last_factor(), 1.0 / 2.5, 1e-12);  // optimal factor 1 / (1 - a)
  aitken.reset();
  EXPECT_DOUBLE_EQ(aitken.last_factor(), 0.3);
}

TEST(Convergence, AbsoluteAndRelativeCriteria) {
  ConvergenceMeasure m{1e-3, 1e-6};
  EXPECT_TRUE(m.evaluate({0.0}, {5e-4}).converged);        // absolute
  EXPECT_FALSE(m.evaluate({1000.0}, {1000.1}).converged);  // 1e-4 relative, above both
  EXPECT_TRUE(m.evaluate({1e4}, {1e4 + 1e-3}).converged);  // 1e-7 relative
  EXPECT_THROW(ConstantRelaxation(0.0), std::invalid_argument);
}
