#include "rotor/flow/anderson.hpp"

#include <Eigen/Dense>

#include <cmath>

namespace rotor::flow {

void AndersonMixer::mix(const std::vector<double>& x, std::vector<double>& g) {
  if (depth_ == 0) return;
  const std::size_t n = x.size();
  std::vector<double> f(n);
  for (std::size_t i = 0; i < n; ++i) f[i] = g[i] - x[i];
  if (have_prev_) {
    std::vector<double> a(n), b(n);
    for (std::size_t i = 0; i < n; ++i) { a[i] = f[i] - f_prev_[i]; b[i] = g[i] - g_prev_[i]; }
    df_.push_back(std::move(a));
    dg_.push_back(std::move(b));
    if (static_cast<int>(df_.size()) > depth_) { df_.pop_front(); dg_.pop_front(); }
  }
  f_prev_ = f;
  g_prev_ = g;
  have_prev_ = true;
  const int m = static_cast<int>(df_.size());
  if (m == 0) return;
  Eigen::MatrixXd A(m, m);
  Eigen::VectorXd rhs(m);
  for (int p = 0; p < m; ++p) {
    for (int q = 0; q <= p; ++q) {
      double s = 0;
      for (std::size_t i = 0; i < n; ++i) s += df_[p][i] * df_[q][i];
      A(p, q) = A(q, p) = s;
    }
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) s += df_[p][i] * f[i];
    rhs(p) = s;
  }
  double tr = 0;
  for (int p = 0; p < m; ++p) tr += A(p, p);
  if (!(tr > 0) || !std::isfinite(tr)) { reset(); return; }
  for (int p = 0; p < m; ++p) A(p, p) += 1e-12 * tr;
  const Eigen::VectorXd gam = A.ldlt().solve(rhs);
  if (!gam.allFinite()) { reset(); return; }
  for (int p = 0; p < m; ++p)
    for (std::size_t i = 0; i < n; ++i) g[i] -= gam(p) * dg_[p][i];
}

}  // namespace rotor::flow
