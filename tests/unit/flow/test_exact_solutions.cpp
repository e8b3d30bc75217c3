// Exact compressible solutions of the steady potential equation on a curvilinear (non-orthogonal)
// annulus-sector grid with Dirichlet data: observed order of accuracy from three grids.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "rotor/flow/potential_solver.hpp"

using namespace rotor::flow;

namespace {

// density from the stagnation-normalised Bernoulli relation (air at rest at infinity, V_f = 0)
double rho_of_q(double q) { return std::pow(1.0 - 0.5 * (kGamma - 1.0) * q * q, 1.0 / (kGamma - 1.0)); }

double max_error(int n, const std::function<double(const Vec3&)>& exact, double* rho_err = nullptr,
                 const std::function<double(const Vec3&)>& rho_exact = {},
                 SteadyMethod method = SteadyMethod::PseudoTime) {
  const Grid g = make_sector_grid(n, n, 1.0, 2.0, 0.1, 1.1, 1.0);
  SolverOptions op;
  op.far_field = FarFieldType::Fixed;
  op.steady_method = method;
  op.steady_dt_min = 0.01;
  op.steady_dt_max = 2.0;
  PotentialSolver s(g, FrameMotion{}, op);
  // Smooth initial perturbation of the exact field (10 % in the interior, zero on the boundary).
  // The earlier start (0.9 x exact inside, exact on the boundary) put a jump of 0.1 Phi across the
  // first cell: gradients ~ 0.1 Phi / h made the initial state locally supersonic or vacuum on fine
  // grids, which is what diverged, not the scheme.
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double b = std::sin(kPi * i / (n - 1.0)) * std::sin(kPi * j / (n - 1.0));
      s.phi()[g.idx(i, j, 0)] = (1.0 - 0.1 * b) * exact(g.x[g.idx(i, j, 0)]);
    }
  s.refresh();
  std::vector<IterationRecord> h;
  const SolveStatus st = s.solve_steady(method == SteadyMethod::Newton ? 30 : 4000, 1e-11, &h);
  EXPECT_EQ(st, SolveStatus::Ok) << "n = " << n;
  std::printf("  n = %d: %zu iterations\n", n, h.size());
  double e = 0, er = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::size_t k = g.idx(i, j, 0);
      e = std::max(e, std::abs(s.phi()[k] - exact(g.x[k])));
      if (rho_exact && i > 0 && j > 0 && i < n - 1 && j < n - 1)
        er = std::max(er, std::abs(s.density()[k] - rho_exact(g.x[k])));
    }
  if (rho_err) *rho_err = er;
  return e;
}

}  // namespace

class FlowExactMethod : public ::testing::TestWithParam<SteadyMethod> {};

TEST_P(FlowExactMethod, CompressibleVortexSecondOrder) {
  const double G = 2.0 * kPi * 0.7;  // q = 0.7 at r = 1: local Mach 0.74, density 0.77
  auto exact = [&](const Vec3& x) { return G * std::atan2(x.z, x.y) / (2.0 * kPi); };
  auto rex = [&](const Vec3& x) { return rho_of_q(G / (2.0 * kPi * std::hypot(x.y, x.z))); };
  double r1, r2, r3;
  const SteadyMethod m = GetParam();
  const double e1 = max_error(17, exact, &r1, rex, m), e2 = max_error(33, exact, &r2, rex, m),
               e3 = max_error(65, exact, &r3, rex, m);
  const double p12 = std::log2(e1 / e2), p23 = std::log2(e2 / e3);
  std::printf("vortex: phi error %.3e %.3e %.3e  order %.2f %.2f; rho error %.3e %.3e %.3e order %.2f\n", e1, e2,
              e3, p12, p23, r1, r2, r3, std::log2(r2 / r3));
  EXPECT_GT(p23, 1.8);
  EXPECT_LT(p23, 2.3);
  EXPECT_GT(std::log2(r2 / r3), 1.7);
}

TEST_P(FlowExactMethod, CompressibleSourceSecondOrder) {
  const SteadyMethod meth = GetParam();
  // rho q r = m with the subsonic branch, q(1) = 0.5; Phi(r) = int_1^r q dr tabulated finely.
  const double m = rho_of_q(0.5) * 0.5;
  auto q_of_r = [&](double r) {
    double q = m / r;
    for (int it = 0; it < 60; ++it) {
      const double f = rho_of_q(q) * q * r - m;
      const double dq = 1e-7;
      const double df = (rho_of_q(q + dq) * (q + dq) * r - rho_of_q(q - dq) * (q - dq) * r) / (2 * dq);
      q -= f / df;
    }
    return q;
  };
  const int nt = 20001;
  std::vector<double> tab(nt, 0.0), qt(nt);
  for (int n = 0; n < nt; ++n) qt[n] = q_of_r(1.0 + 1.2 * n / (nt - 1));
  for (int n = 1; n < nt; ++n) tab[n] = tab[n - 1] + 0.5 * (qt[n] + qt[n - 1]) * 1.2 / (nt - 1);
  auto exact = [&](const Vec3& x) {
    const double r = std::hypot(x.y, x.z), u = (r - 1.0) / 1.2 * (nt - 1);
    const int n = std::clamp(static_cast<int>(u), 0, nt - 2);
    return tab[n] + (u - n) * (tab[n + 1] - tab[n]);
  };
  const double e1 = max_error(17, exact, nullptr, {}, meth), e2 = max_error(33, exact, nullptr, {}, meth),
               e3 = max_error(65, exact, nullptr, {}, meth);
  const double p23 = std::log2(e2 / e3);
  std::printf("source: phi error %.3e %.3e %.3e  order %.2f %.2f\n", e1, e2, e3, std::log2(e1 / e2), p23);
  EXPECT_GT(p23, 1.8);
  EXPECT_LT(p23, 2.3);
}

INSTANTIATE_TEST_SUITE_P(FlowExact, FlowExactMethod,
                         ::testing::Values(SteadyMethod::PseudoTime, SteadyMethod::Newton),
                         [](const auto& info) {
                           return std::string(info.param == SteadyMethod::Newton ? "Newton" : "PseudoTimeAF");
                         });
