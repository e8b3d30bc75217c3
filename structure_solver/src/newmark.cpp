#include "rotor/structure/newmark.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <cmath>
#include <stdexcept>

namespace rotor::structure {

// K_eff is symmetric unless C carries the (skew) gyroscopic matrix; pick LDL^T or LU accordingly.
struct Newmark::Factorisation {
  using Sym = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower>;
  using Lu = Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>>;
  Sym sym;
  Lu lu;
  bool symmetric = true;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> mass;

  Eigen::VectorXd solve(const Eigen::VectorXd& b) const {
    if (symmetric) return sym.solve(b);
    return lu.solve(b);
  }
};

Newmark::Newmark(Eigen::SparseMatrix<double> m, Eigen::SparseMatrix<double> c, Eigen::SparseMatrix<double> k,
                 double dt, NewmarkParameters p)
    : m_(std::move(m)), c_(std::move(c)), k_(std::move(k)), dt_(dt), fac_(std::make_unique<Factorisation>()) {
  const auto n = m_.rows();
  if (m_.cols() != n || c_.rows() != n || c_.cols() != n || k_.rows() != n || k_.cols() != n) {
    throw std::invalid_argument("Newmark: M, C and K must be square and of equal size");
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("Newmark: dt must be > 0 [s]");
  if (!(p.delta >= 0.5) || !(p.alpha >= 0.25 * (p.delta + 0.5) * (p.delta + 0.5))) {
    throw std::invalid_argument(
        "Newmark: parameters must satisfy delta >= 1/2 and alpha >= (delta + 1/2)^2 / 4 (use 0.25, 0.5)");
  }
  a0_ = 1.0 / (p.alpha * dt * dt);
  a1_ = p.delta / (p.alpha * dt);
  a2_ = 1.0 / (p.alpha * dt);
  a3_ = 1.0 / (2.0 * p.alpha);
  a4_ = p.delta / p.alpha;
  a5_ = (p.delta / (2.0 * p.alpha) - 1.0) * dt;
  const Eigen::SparseMatrix<double> k_eff = k_ + a0_ * m_ + a1_ * c_;
  const double asym = Eigen::SparseMatrix<double>(c_ - Eigen::SparseMatrix<double>(c_.transpose())).norm();
  fac_->symmetric = asym <= 1e-14 * (1.0 + c_.norm());
  if (fac_->symmetric) {
    fac_->sym.compute(k_eff);
    if (fac_->sym.info() != Eigen::Success) status_ = Status::kSingular;
  } else {
    fac_->lu.compute(k_eff);
    if (fac_->lu.info() != Eigen::Success) status_ = Status::kSingular;
  }
  fac_->mass.compute(m_);
  if (fac_->mass.info() != Eigen::Success) status_ = Status::kSingular;
}

Newmark::~Newmark() = default;
Newmark::Newmark(Newmark&&) noexcept = default;
Newmark& Newmark::operator=(Newmark&&) noexcept = default;

NewmarkState Newmark::initial_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                    const Eigen::VectorXd& load, double time) const {
  if (q.size() != size() || qdot.size() != size() || load.size() != size()) {
    throw std::invalid_argument("Newmark::initial_state: q, qdot and load must have size() entries");
  }
  NewmarkState s{q, qdot, Eigen::VectorXd::Zero(size()), load, time};
  if (status_ == Status::kSuccess) s.qddot = fac_->mass.solve(load - c_ * qdot - k_ * q);
  return s;
}

Status Newmark::step(NewmarkState& s, const Eigen::VectorXd& load_next) const {
  if (load_next.size() != size() || s.q.size() != size()) {
    throw std::invalid_argument("Newmark::step: state and load must have size() entries");
  }
  if (status_ != Status::kSuccess) return status_;
  const Eigen::VectorXd rhs =
      (load_next - s.load) + m_ * (a2_ * s.qdot + a3_ * s.qddot) + c_ * (a4_ * s.qdot + a5_ * s.qddot);
  const Eigen::VectorXd dq = fac_->solve(rhs);
  if (!dq.allFinite()) return Status::kDiverged;
  const Eigen::VectorXd dqdot = a1_ * dq - a4_ * s.qdot - a5_ * s.qddot;
  const Eigen::VectorXd dqddot = a0_ * dq - a2_ * s.qdot - a3_ * s.qddot;
  s.q += dq;
  s.qdot += dqdot;
  s.qddot += dqddot;
  s.load = load_next;
  s.time += dt_;
  return Status::kSuccess;
}

double Newmark::energy(const NewmarkState& s) const {
  return 0.5 * s.qdot.dot(m_ * s.qdot) + 0.5 * s.q.dot(k_ * s.q);
}

}  // namespace rotor::structure
