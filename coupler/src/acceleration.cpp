#include "rotor/coupling/acceleration.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace rotor::coupling {
namespace {

std::vector<double> relax(const std::vector<double>& x, const std::vector<double>& x_tilde, double omega) {
  assert(x.size() == x_tilde.size());
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i] + omega * (x_tilde[i] - x[i]);
  return out;
}

}  // namespace

ConstantRelaxation::ConstantRelaxation(double omega) : omega_(omega) {
  if (!(omega > 0 && omega <= 2))
    throw std::invalid_argument("coupling.relaxation_factor must lie in (0, 2]; got " + std::to_string(omega));
}

std::vector<double> ConstantRelaxation::next(const std::vector<double>& x, const std::vector<double>& xt) {
  return relax(x, xt, omega_);
}

AitkenRelaxation::AitkenRelaxation(double initial_omega, double max_omega)
    : initial_(initial_omega), max_(max_omega), omega_(initial_omega) {
  if (!(initial_omega > 0 && initial_omega <= max_omega))
    throw std::invalid_argument("coupling.relaxation_factor must lie in (0, " + std::to_string(max_omega) +
                                "]; got " + std::to_string(initial_omega));
}

void AitkenRelaxation::reset() {
  omega_ = initial_;
  previous_residual_.clear();
}

std::vector<double> AitkenRelaxation::next(const std::vector<double>& x, const std::vector<double>& xt) {
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) r[i] = xt[i] - x[i];
  if (previous_residual_.size() == r.size()) {
    double num = 0, den = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double dr = r[i] - previous_residual_[i];
      num += previous_residual_[i] * dr;
      den += dr * dr;
    }
    // A vanishing residual change leaves the factor as it is (nothing to learn from).
    if (den > 0) omega_ = std::clamp(-omega_ * num / den, -max_, max_);
  }
  previous_residual_ = std::move(r);
  return relax(x, xt, omega_);
}

ConvergenceMeasure::Result ConvergenceMeasure::evaluate(const std::vector<double>& x,
                                                        const std::vector<double>& xt) const {
  double d2 = 0, n2 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    d2 += (xt[i] - x[i]) * (xt[i] - x[i]);
    n2 += xt[i] * xt[i];
  }
  Result r;
  r.abs = std::sqrt(d2);
  r.rel = n2 > 0 ? r.abs / std::sqrt(n2) : (r.abs > 0 ? INFINITY : 0.0);
  r.converged = r.abs <= abs_tol || r.abs <= rel_tol * std::sqrt(n2);
  return r;
}

}  // namespace rotor::coupling
