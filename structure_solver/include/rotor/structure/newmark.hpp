#pragma once
// Newmark time integration of M q'' + C q' + K q = P(t) on any linear operator (M, C, K): the beam model
// supplies the matrices (beam_model.hpp), this class only steps (style.md section 2).
//
// Incremental form of DESIGN.md section 5:
//   (K + a0 M + a1 C) dq = dP + M (a2 q' + a3 q'') + C (a4 q' + a5 q'')
//   dq' = a1 dq - a4 q' - a5 q'',   dq'' = a0 dq - a2 q' - a3 q''
// with a0 = 1/(alpha dt^2), a1 = delta/(alpha dt), a2 = 1/(alpha dt), a3 = 1/(2 alpha), a4 = delta/alpha,
// a5 = (delta/(2 alpha) - 1) dt. We re-derived the velocity update from q'_{n+1} = q'_n + dt[(1 - delta)
// q''_n + delta q''_{n+1}] with dq'' = a0 dq - a2 q' - a3 q'': dq' = a1 dq - a4 q' + dt (1 - delta/(2 alpha))
// q'', i.e. the seed's a5 = (delta/(2 alpha) - 1) dt is right (and vanishes for alpha = 1/4, delta = 1/2).
// The effective stiffness is factorised once in the constructor and reused by every step.
//
// Call sequence: Newmark nm(M, C, K, dt); auto s = nm.initial_state(q0, v0, P0, t0);
//   loop { NewmarkState saved = s;  nm.step(s, P_next);  (implicit coupling: s = saved; step again) }

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>

#include "rotor/structure/dofs.hpp"

namespace rotor::structure {

struct NewmarkParameters {
  double alpha = 0.25;  // the seed's alpha (= beta of the usual notation)
  double delta = 0.5;   // the seed's delta (= gamma)
};

// Complete integrator state: a value type, copy it to save, assign it to restore (implicit coupling
// sub-iterations, checkpoints). `load` is P at `time`, needed because the step is incremental in P.
struct NewmarkState {
  Eigen::VectorXd q, qdot, qddot, load;
  double time = 0.0;
};

class Newmark {
 public:
  // Throws std::invalid_argument for inconsistent sizes, dt <= 0 or parameters outside the
  // unconditionally stable range (delta >= 1/2, alpha >= (delta + 1/2)^2 / 4). Factorisation failure is
  // reported by status().
  Newmark(Eigen::SparseMatrix<double> m, Eigen::SparseMatrix<double> c, Eigen::SparseMatrix<double> k,
          double dt, NewmarkParameters params = {});
  ~Newmark();
  Newmark(Newmark&&) noexcept;
  Newmark& operator=(Newmark&&) noexcept;

  Status status() const { return status_; }
  double dt() const { return dt_; }
  int size() const { return static_cast<int>(m_.rows()); }

  // Consistent start: q'' from M q'' = P - C q' - K q.
  NewmarkState initial_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                             const Eigen::VectorXd& load, double time = 0.0) const;

  // @pre state from initial_state() or a previous step, status() == kSuccess.
  // @post state advanced by dt to load_next; returns kDiverged on non-finite results (state unchanged).
  Status step(NewmarkState& state, const Eigen::VectorXd& load_next) const;

  // Mechanical energy 1/2 q'^T M q' + 1/2 q^T K q (for diagnostics and tests).
  double energy(const NewmarkState& state) const;

 private:
  struct Factorisation;
  Eigen::SparseMatrix<double> m_, c_, k_;
  double dt_;
  double a0_, a1_, a2_, a3_, a4_, a5_;
  Status status_ = Status::kSuccess;
  std::unique_ptr<Factorisation> fac_;
};

}  // namespace rotor::structure
