#pragma once
// Modal analysis about a configuration (normally the steady equilibrium, equilibrium.hpp).

#include <Eigen/Dense>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "rotor/structure/beam_model.hpp"
#include "rotor/structure/eigen_solvers.hpp"

namespace rotor::structure {

// Kind of a mode, from the energy fractions of its hub-frame DOF groups: flap = (w, theta_y) out of the
// plane of rotation, lag = (v, theta_z) in the plane, torsion = theta_x, axial = u.
enum class ModeKind { kFlap = 0, kLag = 1, kTorsion = 2, kAxial = 3 };
const char* to_string(ModeKind k);

struct Mode {
  double frequency_hz = 0.0;
  ModeKind kind = ModeKind::kFlap;
  int kind_index = 0;                       // 1-based number within its kind (flap 1, flap 2, ...)
  std::array<double, 4> energy_fraction{};  // indexed by ModeKind; mean of kinetic and strain fractions
  Eigen::VectorXd shape;                    // full vector (6 per node), largest entry +1
};

enum class EigenMethod { kAuto, kDense, kSparse };

struct ModalOptions {
  int modes = 10;
  // Auto: dense up to dense_limit free DOF (symmetric problem) or gyroscopic_dense_limit (the dense
  // state-space eigenproblem costs O((2n)^3)), sparse above.
  EigenMethod method = EigenMethod::kAuto;
  int dense_limit = 300;
  int gyroscopic_dense_limit = 60;
  double shift = std::numeric_limits<double>::quiet_NaN();  // [rad^2/s^2]; NaN: -(1 + Omega^2)
  ShiftInvertBackend backend = ShiftInvertBackend::kCholmodLDLT;
};

struct ModalResult {
  Status status = Status::kSuccess;
  std::string message;
  bool gyroscopic = false;  // true if Coriolis was included (PhysicsOptions::coriolis)
  std::vector<Mode> modes;  // ascending frequency

  // Frequency [Hz] of the index-th (1-based) mode of a kind, NaN if absent.
  double frequency_hz(ModeKind kind, int index) const;
};

// Modes of the model linearised about q_full (total displacement, full vector; zero = undeformed).
// With PhysicsOptions::coriolis the gyroscopic problem is solved (state space, dense or Spectra Arnoldi);
// otherwise the symmetric K x = omega^2 M x (dense or Spectra shift-invert). ModalOptions::method picks.
ModalResult modal_analysis(const BeamModel& model, const Eigen::VectorXd& q_full,
                           const ModalOptions& options = {});

}  // namespace rotor::structure
