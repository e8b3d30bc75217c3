#include "rotor/structure/eigen_solvers.hpp"

#include <Spectra/MatOp/SparseSymMatProd.h>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
// GCC 12 reports a false -Wuse-after-free inside Eigen's allocator as inlined into Spectra's Hessenberg
// eigen solver; silence it for the third-party headers only.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuse-after-free"
#endif
#include <Spectra/GenEigsSolver.h>
#include <Spectra/SymGEigsShiftSolver.h>
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
#pragma GCC diagnostic pop
#endif
#include <algorithm>
#include <cmath>
#include <complex>
#include <exception>
#include <numeric>
#include <stdexcept>

namespace rotor::structure {
namespace {

using SpMat = Eigen::SparseMatrix<double>;

// Spectra shift-invert operator y = (K - sigma M)^-1 x over any Eigen sparse LDL^T-like solver. A failed
// factorisation is recorded, not thrown, so the caller can report it as a status.
template <typename Solver>
class ShiftInvertOp {
 public:
  using Scalar = double;
  ShiftInvertOp(const SpMat& k, const SpMat& m) : k_(k), m_(m) {}
  Eigen::Index rows() const { return k_.rows(); }
  Eigen::Index cols() const { return k_.cols(); }
  void set_shift(double sigma) {
    SpMat a = k_ - sigma * m_;
    solver_.compute(a);
    ok_ = solver_.info() == Eigen::Success;
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, k_.rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, k_.rows());
    if (ok_) {
      y = solver_.solve(x);
    } else {
      y.setZero();
    }
  }
  bool ok() const { return ok_; }

 private:
  const SpMat& k_;
  const SpMat& m_;
  Solver solver_;
  bool ok_ = false;
};

template <typename Solver>
EigenPairs run_spectra(const SpMat& k, const SpMat& m, int nev, double sigma) {
  EigenPairs out;
  const int n = static_cast<int>(k.rows());
  const int ncv = std::min(n, std::max(2 * nev + 1, nev + 20));
  using Op = ShiftInvertOp<Solver>;
  using BOp = Spectra::SparseSymMatProd<double>;
  Op op(k, m);
  BOp bop(m);
  try {
    Spectra::SymGEigsShiftSolver<Op, BOp, Spectra::GEigsMode::ShiftInvert> solver(op, bop, nev, ncv, sigma);
    if (!op.ok()) {
      out.status = Status::kSingular;
      return out;
    }
    solver.init();
    solver.compute(Spectra::SortRule::LargestMagn, 2000, 1e-12, Spectra::SortRule::SmallestAlge);
    if (solver.info() != Spectra::CompInfo::Successful) {
      out.status = Status::kNotConverged;
      return out;
    }
    out.values = solver.eigenvalues();
    out.vectors = solver.eigenvectors();
  } catch (const std::exception&) {
    out.status = Status::kSingular;
  }
  return out;
}

Eigen::MatrixXd dense(const SpMat& a) { return Eigen::MatrixXd(a); }

// Symmetric diagonal scaling D = diag(M)^-1/2. Translations and slopes of a beam carry stiffness and mass
// of very different magnitude (EI/h^3 vs EI/h, m h vs m h^3), but their ratios are alike, so D K D and
// D M D are far better conditioned; eigenvalues are unchanged and x = D y.
Eigen::VectorXd mass_scaling(const SpMat& m) {
  Eigen::VectorXd d = m.diagonal();
  for (Eigen::Index i = 0; i < d.size(); ++i) d[i] = d[i] > 0.0 ? 1.0 / std::sqrt(d[i]) : 1.0;
  return d;
}

SpMat scaled(const SpMat& a, const Eigen::VectorXd& d) { return d.asDiagonal() * a * d.asDiagonal(); }

void check_sizes(const SpMat& k, const SpMat& m, int nev, const char* who) {
  if (k.rows() != k.cols() || m.rows() != m.cols() || k.rows() != m.rows()) {
    throw std::invalid_argument(std::string(who) + ": K and M must be square and of equal size");
  }
  if (nev < 1 || nev >= k.rows()) throw std::invalid_argument(std::string(who) + ": need 1 <= nev < n");
}

// y = (B - sigma A)^-1 A x for the first-order form A z' = B z, A = diag(I, M), B = [[0, I], [-K, -G]].
// With (w1, w2) = (B - sigma A)^-1 (r1, r2): (K + sigma G + sigma^2 M) w1 = -r2 - (G + sigma M) r1 and
// w2 = r1 + sigma w1, where (r1, r2) = (x1, M x2).
class GyroscopicShiftInvertOp {
 public:
  using Scalar = double;
  GyroscopicShiftInvertOp(const SpMat& k, const SpMat& m, const SpMat& g, double sigma)
      : m_(m), g_(g), sigma_(sigma), n_(k.rows()) {
    const SpMat q = k + sigma * g + (sigma * sigma) * m;
    lu_.compute(q);
    ok_ = lu_.info() == Eigen::Success;
  }
  bool ok() const { return ok_; }
  Eigen::Index rows() const { return 2 * n_; }
  Eigen::Index cols() const { return 2 * n_; }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x1(x_in, n_), x2(x_in + n_, n_);
    Eigen::Map<Eigen::VectorXd> y1(y_out, n_), y2(y_out + n_, n_);
    const Eigen::VectorXd r2 = m_ * x2;
    y1 = lu_.solve(-r2 - g_ * x1 - sigma_ * (m_ * x1));
    y2 = x1 + sigma_ * y1;
  }

 private:
  const SpMat& m_;
  const SpMat& g_;
  double sigma_;
  Eigen::Index n_;
  Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> lu_;
  bool ok_ = false;
};

// Keep one eigenvalue of each conjugate pair (Im >= 0), sorted by frequency, the first nev.
GyroscopicPairs select_pairs(const Eigen::VectorXcd& mu, const Eigen::MatrixXcd& z, double sigma, int nev,
                             Eigen::Index n) {
  GyroscopicPairs out;
  std::vector<std::complex<double>> lambda;
  std::vector<Eigen::Index> column;
  const double scale = std::abs(sigma);
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    if (std::abs(mu[i]) < 1e-300) continue;
    const std::complex<double> l = sigma + 1.0 / mu[i];
    if (l.imag() < -1e-9 * std::max(scale, std::abs(l))) continue;
    lambda.push_back(l);
    column.push_back(i);
  }
  std::vector<std::size_t> order(lambda.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return std::abs(lambda[x].imag()) < std::abs(lambda[y].imag());
  });
  const int count = std::min<int>(nev, static_cast<int>(order.size()));
  out.omega.resize(count);
  out.decay.resize(count);
  out.vectors.resize(n, count);
  for (int j = 0; j < count; ++j) {
    out.omega[j] = std::abs(lambda[order[j]].imag());
    out.decay[j] = lambda[order[j]].real();
    out.vectors.col(j) = z.col(column[order[j]]).head(n);
  }
  if (count < nev) out.status = Status::kNotConverged;
  return out;
}

}  // namespace

EigenPairs solve_dense(const SpMat& k, const SpMat& m, int nev) {
  check_sizes(k, m, nev, "solve_dense");
  EigenPairs out;
  const Eigen::VectorXd d = mass_scaling(m);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(dense(scaled(k, d)), dense(scaled(m, d)),
                                                               Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (es.info() != Eigen::Success) {
    out.status = Status::kSingular;
    return out;
  }
  out.values = es.eigenvalues().head(nev);
  out.vectors = d.asDiagonal() * es.eigenvectors().leftCols(nev);
  return out;
}

EigenPairs solve_shift_invert(const SpMat& k, const SpMat& m, int nev, double sigma,
                              ShiftInvertBackend backend) {
  check_sizes(k, m, nev, "solve_shift_invert");
  const Eigen::VectorXd d = mass_scaling(m);
  const SpMat ks = scaled(k, d), ms = scaled(m, d);
  EigenPairs out{Status::kSingular, {}, {}};
  switch (backend) {
    case ShiftInvertBackend::kCholmodLDLT:
      out = run_spectra<Eigen::CholmodSimplicialLDLT<SpMat, Eigen::Lower>>(ks, ms, nev, sigma);
      break;
    case ShiftInvertBackend::kSimplicialLDLT:
      out = run_spectra<Eigen::SimplicialLDLT<SpMat, Eigen::Lower>>(ks, ms, nev, sigma);
      break;
  }
  if (out.status == Status::kSuccess) out.vectors = d.asDiagonal() * out.vectors;
  return out;
}

GyroscopicPairs solve_gyroscopic_dense(const SpMat& k, const SpMat& m, const SpMat& g, int nev,
                                       double sigma) {
  check_sizes(k, m, nev, "solve_gyroscopic_dense");
  if (g.rows() != k.rows() || g.cols() != k.cols()) {
    throw std::invalid_argument("solve_gyroscopic_dense: G must have the size of K");
  }
  if (!(sigma < 0.0)) throw std::invalid_argument("solve_gyroscopic_dense: sigma must be negative");
  GyroscopicPairs out;
  const Eigen::Index n = k.rows();
  // First-order form A z' = B z, z = (x, x'), A = diag(I, M), B = [[0, I], [-K, -G]].
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n), b = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a.topLeftCorner(n, n).setIdentity();
  a.bottomRightCorner(n, n) = dense(m);
  b.topRightCorner(n, n).setIdentity();
  b.bottomLeftCorner(n, n) = -dense(k);
  b.bottomRightCorner(n, n) = -dense(g);
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(b - sigma * a);
  const Eigen::MatrixXd c = lu.solve(a);
  if (!c.allFinite()) {
    out.status = Status::kSingular;
    return out;
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(c, true);
  if (es.info() != Eigen::Success) {
    out.status = Status::kNotConverged;
    return out;
  }
  // mu = 1 / (lambda - sigma): the low modes are the dominant mu.
  return select_pairs(es.eigenvalues(), es.eigenvectors(), sigma, nev, n);
}

GyroscopicPairs solve_gyroscopic_sparse(const SpMat& k, const SpMat& m, const SpMat& g, int nev,
                                        double sigma) {
  check_sizes(k, m, nev, "solve_gyroscopic_sparse");
  if (g.rows() != k.rows() || g.cols() != k.cols()) {
    throw std::invalid_argument("solve_gyroscopic_sparse: G must have the size of K");
  }
  if (!(sigma < 0.0)) throw std::invalid_argument("solve_gyroscopic_sparse: sigma must be negative");
  GyroscopicPairs out;
  const Eigen::Index n = k.rows();
  GyroscopicShiftInvertOp op(k, m, g, sigma);
  if (!op.ok()) {
    out.status = Status::kSingular;
    return out;
  }
  // Conjugate pairs: ask for both members, plus slack so a pair is not split at the cut.
  const int want = static_cast<int>(std::min<Eigen::Index>(2 * nev + 2, 2 * n - 2));
  const int ncv = static_cast<int>(std::min<Eigen::Index>(2 * n, std::max(2 * want + 1, want + 30)));
  try {
    Spectra::GenEigsSolver<GyroscopicShiftInvertOp> solver(op, want, ncv);
    solver.init();
    solver.compute(Spectra::SortRule::LargestMagn, 2000, 1e-12);
    if (solver.info() != Spectra::CompInfo::Successful) {
      out.status = Status::kNotConverged;
      return out;
    }
    return select_pairs(solver.eigenvalues(), solver.eigenvectors(), sigma, nev, n);
  } catch (const std::exception&) {
    out.status = Status::kSingular;
  }
  return out;
}

}  // namespace rotor::structure
