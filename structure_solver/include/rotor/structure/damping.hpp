#pragma once
// Rayleigh structural damping C = a0 M + a1 K.

#include <Eigen/Sparse>

namespace rotor::structure {

struct RayleighCoefficients {
  double a0 = 0.0;  // [1/s]
  double a1 = 0.0;  // [s]
};

// Coefficients giving damping ratio zeta1 at omega1 and zeta2 at omega2 [rad/s] (zeta = a0/(2 w) + a1 w/2).
// Throws std::invalid_argument if the frequencies are not positive and distinct or a ratio is negative.
RayleighCoefficients rayleigh_from_modal(double omega1, double zeta1, double omega2, double zeta2);

// Damping ratio of the Rayleigh model at omega [rad/s].
double rayleigh_ratio(const RayleighCoefficients& c, double omega);

Eigen::SparseMatrix<double> rayleigh_matrix(const RayleighCoefficients& c,
                                            const Eigen::SparseMatrix<double>& m,
                                            const Eigen::SparseMatrix<double>& k);

}  // namespace rotor::structure
