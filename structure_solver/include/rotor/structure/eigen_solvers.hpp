#pragma once
// Interchangeable eigen back ends for K x = omega^2 M x (style.md section 5: one interface, several
// back ends, one generic test), plus the dense gyroscopic solver for M x'' + G x' + K x = 0.

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include "rotor/structure/dofs.hpp"

namespace rotor::structure {

struct EigenPairs {
  Status status = Status::kSuccess;
  Eigen::VectorXd values;   // omega^2 [rad^2/s^2], ascending
  Eigen::MatrixXd vectors;  // columns, M-orthonormal
};

// Dense reference (Eigen GeneralizedSelfAdjointEigenSolver); accurate to about eps ||K||/||M|| in the
// eigenvalue, so use it for small models (toolchain.md pitfall 15). M must be positive definite.
EigenPairs solve_dense(const Eigen::SparseMatrix<double>& k, const Eigen::SparseMatrix<double>& m, int nev);

enum class ShiftInvertBackend {
  kCholmodLDLT,     // CHOLMOD simplicial LDL^T: handles an indefinite K - sigma M
  kSimplicialLDLT,  // Eigen SimplicialLDLT
};

// Spectra SymGEigsShiftSolver, shift-invert about sigma [rad^2/s^2]: the nev eigenvalues nearest sigma
// from above when sigma is below the spectrum. LDL^T keeps working if the rotating K has negative terms
// or sigma is interior. Non-convergence and factorisation failure are returned as status.
EigenPairs solve_shift_invert(const Eigen::SparseMatrix<double>& k, const Eigen::SparseMatrix<double>& m,
                              int nev, double sigma,
                              ShiftInvertBackend backend = ShiftInvertBackend::kCholmodLDLT);

struct GyroscopicPairs {
  Status status = Status::kSuccess;
  Eigen::VectorXd omega;     // [rad/s], ascending, one per conjugate pair
  Eigen::VectorXd decay;     // real part of the eigenvalue [1/s] (about 0 for a conservative system)
  Eigen::MatrixXcd vectors;  // displacement part of each eigenvector
};

// Dense state-space solution of (lambda^2 M + lambda G + K) x = 0 through the shifted inverse
// (B - sigma A)^-1 A, so the low modes are the well-resolved dominant ones and a singular K (e.g. a
// free lag hinge at zero offset) is fine. sigma < 0 [1/s]. Cost O((2n)^3): meant for n up to ~1000.
GyroscopicPairs solve_gyroscopic_dense(const Eigen::SparseMatrix<double>& k,
                                       const Eigen::SparseMatrix<double>& m,
                                       const Eigen::SparseMatrix<double>& g, int nev, double sigma);

// Sparse counterpart: Spectra GenEigsSolver (Arnoldi) on the same shifted inverse, applied through one
// sparse LU of K + sigma G + sigma^2 M (n x n); for large models. Results as solve_gyroscopic_dense.
GyroscopicPairs solve_gyroscopic_sparse(const Eigen::SparseMatrix<double>& k,
                                        const Eigen::SparseMatrix<double>& m,
                                        const Eigen::SparseMatrix<double>& g, int nev, double sigma);

}  // namespace rotor::structure
