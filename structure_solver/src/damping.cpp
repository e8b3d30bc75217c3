#include "rotor/structure/damping.hpp"

#include <cmath>
#include <stdexcept>

namespace rotor::structure {

RayleighCoefficients rayleigh_from_modal(double omega1, double zeta1, double omega2, double zeta2) {
  if (!(omega1 > 0.0) || !(omega2 > 0.0) || std::abs(omega1 - omega2) <= 1e-12 * (omega1 + omega2)) {
    throw std::invalid_argument(
        "rayleigh_from_modal: omega1 and omega2 must be positive and distinct [rad/s]");
  }
  if (!(zeta1 >= 0.0) || !(zeta2 >= 0.0)) {
    throw std::invalid_argument("rayleigh_from_modal: damping ratios zeta1, zeta2 must be >= 0");
  }
  // zeta_i = a0 / (2 w_i) + a1 w_i / 2, solved for (a0, a1).
  const double det = omega2 / omega1 - omega1 / omega2;
  RayleighCoefficients c;
  c.a0 = 2.0 * (zeta1 * omega2 - zeta2 * omega1) / det;
  c.a1 = 2.0 * (zeta2 / omega1 - zeta1 / omega2) / det;
  return c;
}

double rayleigh_ratio(const RayleighCoefficients& c, double omega) {
  return 0.5 * (c.a0 / omega + c.a1 * omega);
}

Eigen::SparseMatrix<double> rayleigh_matrix(const RayleighCoefficients& c,
                                            const Eigen::SparseMatrix<double>& m,
                                            const Eigen::SparseMatrix<double>& k) {
  if (m.rows() != k.rows() || m.cols() != k.cols()) {
    throw std::invalid_argument("rayleigh_matrix: M and K must have the same size");
  }
  return c.a0 * m + c.a1 * k;
}

}  // namespace rotor::structure
