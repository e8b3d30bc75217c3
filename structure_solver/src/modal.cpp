#include "rotor/structure/modal.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rotor::structure {
namespace {

using SpMat = Eigen::SparseMatrix<double>;

// Hub-frame DOF group of each full DOF, as a ModeKind index.
int kind_of_dof(int full_dof) {
  switch (full_dof % kDofsPerNode) {
    case kU:
      return static_cast<int>(ModeKind::kAxial);
    case kV:
    case kThetaZ:
      return static_cast<int>(ModeKind::kLag);
    case kW:
    case kThetaY:
      return static_cast<int>(ModeKind::kFlap);
    default:
      return static_cast<int>(ModeKind::kTorsion);
  }
}

// Energy fractions of a (possibly complex) reduced shape: mean of kinetic and strain fractions, each from
// the diagonal blocks of its DOF group (cross-group terms are coupling, not attributed).
std::array<double, 4> energy_fractions(const BeamModel& model, const StructuralMatrices& mats,
                                       const Eigen::VectorXcd& x) {
  std::array<double, 4> kinetic{}, strain{};
  const int n = model.num_free_dofs();
  std::vector<int> kind(n);
  for (int full = 0; full < model.num_dofs(); ++full) {
    const int r = model.free_index(full);
    if (r >= 0) kind[r] = kind_of_dof(full);
  }
  auto accumulate = [&](const SpMat& a, std::array<double, 4>& e) {
    for (int col = 0; col < a.outerSize(); ++col) {
      for (SpMat::InnerIterator it(a, col); it; ++it) {
        if (kind[it.row()] != kind[col]) continue;
        e[kind[col]] += (std::conj(x[it.row()]) * it.value() * x[col]).real();
      }
    }
  };
  accumulate(mats.mass, kinetic);
  accumulate(mats.stiffness, strain);
  auto normalise = [](std::array<double, 4>& e) {
    double sum = 0.0;
    for (double& v : e) sum += (v = std::max(v, 0.0));
    if (sum > 0.0)
      for (double& v : e) v /= sum;
    return sum > 0.0;
  };
  const bool have_k = normalise(strain);
  const bool have_m = normalise(kinetic);
  std::array<double, 4> f{};
  for (int i = 0; i < 4; ++i) {
    f[i] = have_k && have_m ? 0.5 * (kinetic[i] + strain[i]) : (have_m ? kinetic[i] : strain[i]);
  }
  return f;
}

Eigen::VectorXd real_shape(const BeamModel& model, const Eigen::VectorXcd& x) {
  // Rotate the complex vector so its largest entry is real, keep the real part, scale to +1.
  Eigen::Index imax = 0;
  x.cwiseAbs().maxCoeff(&imax);
  const std::complex<double> phase = std::abs(x[imax]) > 0 ? x[imax] / std::abs(x[imax]) : 1.0;
  Eigen::VectorXd r = (x / phase).real();
  const double peak = r[imax];
  if (peak != 0.0) r /= peak;
  return model.expand(r);
}

void classify(std::vector<Mode>& modes) {
  std::array<int, 4> count{};
  for (Mode& m : modes) {
    const auto it = std::max_element(m.energy_fraction.begin(), m.energy_fraction.end());
    m.kind = static_cast<ModeKind>(it - m.energy_fraction.begin());
    m.kind_index = ++count[static_cast<int>(m.kind)];
  }
}

}  // namespace

const char* to_string(ModeKind k) {
  switch (k) {
    case ModeKind::kFlap:
      return "flap";
    case ModeKind::kLag:
      return "lag";
    case ModeKind::kTorsion:
      return "torsion";
    case ModeKind::kAxial:
      return "axial";
  }
  return "unknown";
}

double ModalResult::frequency_hz(ModeKind kind, int index) const {
  for (const Mode& m : modes) {
    if (m.kind == kind && m.kind_index == index) return m.frequency_hz;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

ModalResult modal_analysis(const BeamModel& model, const Eigen::VectorXd& q_full,
                           const ModalOptions& options) {
  const int n = model.num_free_dofs();
  if (options.modes < 1 || options.modes >= n) {
    throw std::invalid_argument("ModalOptions: modes must be in 1.." + std::to_string(n - 1) +
                                " for this mesh; raise elements or lower modes");
  }
  const StructuralMatrices mats = model.assemble(q_full);
  ModalResult out;
  const double omega = model.rotor_speed();
  const double shift = std::isnan(options.shift) ? -(1.0 + omega * omega) : options.shift;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const bool gyroscopic = model.physics().coriolis && omega != 0.0;
  const int limit = gyroscopic ? options.gyroscopic_dense_limit : options.dense_limit;
  const bool use_dense =
      options.method == EigenMethod::kDense || (options.method == EigenMethod::kAuto && n <= limit);
  if (gyroscopic) {
    out.gyroscopic = true;
    const double sigma = -std::sqrt(std::abs(shift));
    const GyroscopicPairs gp =
        use_dense ? solve_gyroscopic_dense(mats.stiffness, mats.mass, mats.gyroscopic, options.modes, sigma)
                  : solve_gyroscopic_sparse(mats.stiffness, mats.mass, mats.gyroscopic, options.modes, sigma);
    out.status = gp.status;
    for (Eigen::Index j = 0; j < gp.omega.size(); ++j) {
      Mode mode;
      mode.frequency_hz = gp.omega[j] / kTwoPi;
      mode.energy_fraction = energy_fractions(model, mats, gp.vectors.col(j));
      mode.shape = real_shape(model, gp.vectors.col(j));
      out.modes.push_back(std::move(mode));
    }
  } else {
    const EigenPairs ep =
        use_dense ? solve_dense(mats.stiffness, mats.mass, options.modes)
                  : solve_shift_invert(mats.stiffness, mats.mass, options.modes, shift, options.backend);
    out.status = ep.status;
    for (Eigen::Index j = 0; j < ep.values.size(); ++j) {
      Mode mode;
      // A negative eigenvalue is a static instability; report it as a negative frequency.
      const double w2 = ep.values[j];
      mode.frequency_hz = std::copysign(std::sqrt(std::abs(w2)), w2) / kTwoPi;
      const Eigen::VectorXcd x = ep.vectors.col(j).cast<std::complex<double>>();
      mode.energy_fraction = energy_fractions(model, mats, x);
      mode.shape = real_shape(model, x);
      out.modes.push_back(std::move(mode));
    }
  }
  if (out.status != Status::kSuccess) out.message = std::string("eigen solver: ") + to_string(out.status);
  classify(out.modes);
  return out;
}

}  // namespace rotor::structure
