#include "rotor/flow/anderson.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace rotor::flow {

void AndersonMixer::reset() {
  for (auto* q : {&df_, &dg_})
    for (auto& v : *q) spare_.push_back(std::move(v));
  df_.clear();
  dg_.clear();
  have_prev_ = false;
}

namespace {
constexpr std::size_t kChunk = 4096;  // dot products are summed per chunk, then over chunks in order

// Normal equations A = dF^T dF, rhs = dF^T f: one pass over the vectors, chunk partial sums added in
// chunk order (the same sums on any number of threads).
void normal_equations(const std::deque<NodeArray>& df, const NodeArray& f, std::vector<double>& partial,
                      Eigen::MatrixXd& A, Eigen::VectorXd& rhs) {
  const int m = static_cast<int>(df.size());
  const std::size_t n = f.size(), chunks = (n + kChunk - 1) / kChunk;
  const int per = m * (m + 1) / 2 + m;
  partial.assign(chunks * per, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t lo = c * kChunk, hi = std::min(n, lo + kChunk);
    double* out = &partial[c * per];
    int q = 0;
    for (int p = 0; p < m; ++p) {
      for (int r = 0; r <= p; ++r) {
        double s = 0;
        for (std::size_t i = lo; i < hi; ++i) s += df[p][i] * df[r][i];
        out[q++] = s;
      }
      double s = 0;
      for (std::size_t i = lo; i < hi; ++i) s += df[p][i] * f[i];
      out[q++] = s;
    }
  }
  A.resize(m, m);
  rhs.resize(m);
  int q = 0;
  for (int p = 0; p < m; ++p) {
    for (int r = 0; r <= p; ++r, ++q) {
      double s = 0;
      for (std::size_t c = 0; c < chunks; ++c) s += partial[c * per + q];
      A(p, r) = A(r, p) = s;
    }
    double s = 0;
    for (std::size_t c = 0; c < chunks; ++c) s += partial[c * per + q];
    rhs(p) = s;
    ++q;
  }
}

}  // namespace

bool AndersonMixer::mix(const NodeArray& x, NodeArray& g) {
  if (depth_ == 0) return false;
  const std::size_t n = x.size();
  NodeArray& f = f_;
  f.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) f[i] = g[i] - x[i];
  if (have_prev_) {
    if (static_cast<int>(df_.size()) >= depth_) {  // the oldest pair leaves the history
      spare_.push_back(std::move(df_.front()));
      spare_.push_back(std::move(dg_.front()));
      df_.pop_front();
      dg_.pop_front();
    }
    auto take = [&] {
      NodeArray v;
      if (!spare_.empty()) {
        v = std::move(spare_.back());
        spare_.pop_back();
      }
      v.resize(n);
      return v;
    };
    NodeArray a = take(), b = take();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = f[i] - f_prev_[i];
      b[i] = g[i] - g_prev_[i];
    }
    df_.push_back(std::move(a));
    dg_.push_back(std::move(b));
  }
  f_prev_.resize(n);
  g_prev_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    f_prev_[i] = f[i];
    g_prev_[i] = g[i];
  }
  have_prev_ = true;
  const int m = static_cast<int>(df_.size());
  if (m == 0) return false;
  Eigen::MatrixXd A;
  Eigen::VectorXd rhs;
  normal_equations(df_, f, partial_, A, rhs);
  double tr = 0;
  for (int p = 0; p < m; ++p) tr += A(p, p);
  if (!(tr > 0) || !std::isfinite(tr)) {
    reset();
    return false;
  }
  for (int p = 0; p < m; ++p) A(p, p) += 1e-12 * tr;
  const Eigen::VectorXd gam = A.ldlt().solve(rhs);
  if (!gam.allFinite()) {
    reset();
    return false;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    for (int p = 0; p < m; ++p) g[i] -= gam(p) * dg_[p][i];
  return true;
}

}  // namespace rotor::flow
