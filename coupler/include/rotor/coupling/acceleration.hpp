// Relaxation of the interface fixed point x = S(F(x)) of one coupling step (numerics on plain vectors).
//
// Each iteration k the coupling scheme hands in the current iterate x_k and the solvers' answer
// x~_k = S(F(x_k)); the acceleration returns x_{k+1}. reset() starts a new time step.
#pragma once

#include <memory>
#include <vector>

namespace rotor::coupling {

class Acceleration {
 public:
  virtual ~Acceleration() = default;
  virtual void reset() = 0;
  /// The next iterate. @pre x and x_tilde have the same size.
  virtual std::vector<double> next(const std::vector<double>& x, const std::vector<double>& x_tilde) = 0;
  /// Relaxation factor used by the last next().
  virtual double last_factor() const = 0;
};

/// x_{k+1} = x_k + omega (x~_k - x_k).
class ConstantRelaxation final : public Acceleration {
 public:
  explicit ConstantRelaxation(double omega);
  void reset() override {}
  std::vector<double> next(const std::vector<double>& x, const std::vector<double>& x_tilde) override;
  double last_factor() const override { return omega_; }

 private:
  double omega_;
};

/// Aitken's dynamic relaxation: omega_k = -omega_{k-1} r_{k-1}.(r_k - r_{k-1}) / |r_k - r_{k-1}|^2, with
/// r = x~ - x; each step starts from the initial factor (the previous step's factor may be far off).
class AitkenRelaxation final : public Acceleration {
 public:
  explicit AitkenRelaxation(double initial_omega, double max_omega = 2.0);
  void reset() override;
  std::vector<double> next(const std::vector<double>& x, const std::vector<double>& x_tilde) override;
  double last_factor() const override { return omega_; }

 private:
  double initial_, max_, omega_;
  std::vector<double> previous_residual_;
};

/// Convergence of one step: |x~ - x| <= abs_tol or |x~ - x| <= rel_tol |x~| (Euclidean norms).
struct ConvergenceMeasure {
  double abs_tol = 1e-10;
  double rel_tol = 1e-6;
  struct Result {
    double abs = 0, rel = 0;
    bool converged = false;
  };
  Result evaluate(const std::vector<double>& x, const std::vector<double>& x_tilde) const;
};

}  // namespace rotor::coupling
