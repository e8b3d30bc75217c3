#include "rotor/flow/trim.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "rotor/flow/rotor_loads.hpp"

namespace rotor::flow {

namespace {

constexpr double kDifferenceStep = 0.25 * kRotorAeroPi / 180.0;

OperatingState with_controls(OperatingState op, const TrimControls& c) {
  op.theta0 = c.theta0;
  op.theta1c = c.theta1c;
  op.theta1s = c.theta1s;
  return op;
}

double& control(TrimControls& c, int m) { return m == 0 ? c.theta0 : m == 1 ? c.theta1c : c.theta1s; }
double load(const TrimLoads& l, int m) { return m == 0 ? l.thrust : m == 1 ? l.flap_1c : l.flap_1s; }

}  // namespace

TrimLoads revolution_trim_loads(std::span<const double> psi, std::span<const double> blade_thrust,
                                std::span<const double> flap_moment, int blades) {
  const std::size_t n = psi.size();
  if (blade_thrust.size() != n || flap_moment.size() != n || n < 3)
    throw std::invalid_argument("revolution_trim_loads: need equally many (>= 3) azimuths, thrusts, moments");
  TrimLoads l;
  for (std::size_t m = 0; m < n; ++m) {
    l.thrust += blade_thrust[m];
    l.flap_1c += flap_moment[m] * std::cos(psi[m]);
    l.flap_1s += flap_moment[m] * std::sin(psi[m]);
  }
  l.thrust *= static_cast<double>(blades) / n;
  l.flap_1c *= 2.0 / n;
  l.flap_1s *= 2.0 / n;
  return l;
}

namespace {

/// One revolution of the blade flapped by delta(psi) = d[0] + d[1] cos psi + d[2] sin psi about the
/// hinge at e: the trim loads and the mean and first harmonics of the aerodynamic moment about the hinge.
struct FlappedRevolution {
  TrimLoads loads;
  std::array<double, 3> hinge{};  ///< [N m]
};

FlappedRevolution flapped_revolution(const RotorGeometry& g, const OperatingState& op, const Atmosphere& air,
                                     const AirfoilModel& airfoil, std::span<const double> x_stations,
                                     double lambda_i, int azimuths, double e,
                                     const std::array<double, 3>& d) {
  const std::size_t ns = x_stations.size();
  std::vector<double> r(ns), fy(ns), fz(ns), psi(azimuths), thrust(azimuths), moment(azimuths);
  for (std::size_t i = 0; i < ns; ++i) r[i] = x_stations[i] * g.radius;
  FlappedRevolution out;
  for (int n = 0; n < azimuths; ++n) {
    psi[n] = 2.0 * kRotorAeroPi * n / azimuths;
    const double cs = std::cos(psi[n]), sn = std::sin(psi[n]);
    const double delta = d[0] + d[1] * cs + d[2] * sn, rate = op.omega * (d[2] * cs - d[1] * sn);
    for (std::size_t i = 0; i < ns; ++i) {
      SectionMotion m;
      if (r[i] > e) m.flap_slope = delta, m.flap_rate = rate * (r[i] - e);
      const SectionVelocity v = section_velocity(g, op, r[i], psi[n], m, lambda_i * op.omega * g.radius);
      const BladeElementLoads l = blade_element_loads(v, g.chord_at(x_stations[i]), airfoil, air);
      fy[i] = l.fy;
      fz[i] = l.fz;
    }
    const BladeLoadIntegrals b = integrate_blade(r, fy, fz);
    thrust[n] = b.thrust;
    moment[n] = b.flap_moment;
    const double hinge = b.flap_moment - e * b.thrust;
    out.hinge[0] += hinge / azimuths;
    out.hinge[1] += 2.0 * hinge * cs / azimuths;
    out.hinge[2] += 2.0 * hinge * sn / azimuths;
  }
  out.loads = revolution_trim_loads(psi, thrust, moment, g.blade_count);
  return out;
}

/// The flap equation's mean and first harmonics at d [rad].
std::array<double, 3> flap_balance(const FlapHinge& h, const RotorGeometry& g, const OperatingState& op,
                                   const FlappedRevolution& rev, const std::array<double, 3>& d) {
  const double nu2 = h.frequency * h.frequency, scale = 1.0 / (h.inertia * op.omega * op.omega);
  return {nu2 * d[0] + g.precone - scale * rev.hinge[0], (nu2 - 1.0) * d[1] - scale * rev.hinge[1],
          (nu2 - 1.0) * d[2] - scale * rev.hinge[2]};
}

void check_hinge(const FlapHinge& h) {
  if (!(h.inertia > 0) || !(h.frequency >= 0.5) || !(h.radius >= 0))
    throw std::invalid_argument(
        "blade_element_trim_loads: the flap hinge needs an inertia > 0, a frequency >= 0.5 per rev and a "
        "radius >= 0");
}

/// The steady periodic flapping (mean and first harmonics) by Newton's method on the flap balance; its
/// Jacobian by differences, as the aerodynamics are nearly linear in the flapping.
FlappedRevolution flapped_trim_revolution(const RotorGeometry& g, const OperatingState& op,
                                          const Atmosphere& air, const AirfoilModel& airfoil,
                                          std::span<const double> x, double lambda_i, int azimuths,
                                          const FlapHinge& h) {
  check_hinge(h);
  constexpr double kStep = 1e-5, kTolerance = 1e-10;  // [rad]
  std::array<double, 3> d{};
  const auto at = [&](const std::array<double, 3>& dd) {
    return flapped_revolution(g, op, air, airfoil, x, lambda_i, azimuths, h.radius, dd);
  };
  FlappedRevolution rev = at(d);
  for (int it = 0; it < 30; ++it) {
    const std::array<double, 3> f = flap_balance(h, g, op, rev, d);
    Eigen::Matrix3d jac;
    for (int col = 0; col < 3; ++col) {
      std::array<double, 3> dp = d;
      dp[col] += kStep;
      const std::array<double, 3> fp = flap_balance(h, g, op, at(dp), dp);
      for (int row = 0; row < 3; ++row) jac(row, col) = (fp[row] - f[row]) / kStep;
    }
    const Eigen::Vector3d step = jac.fullPivLu().solve(-Eigen::Vector3d(f[0], f[1], f[2]));
    for (int m = 0; m < 3; ++m) d[m] += step[m];
    rev = at(d);
    if (step.cwiseAbs().maxCoeff() < kTolerance) return rev;
  }
  throw std::runtime_error(
      "blade_element_trim_loads: the blade's flapping did not converge in 30 Newton steps");
}

}  // namespace

TrimLoads blade_element_trim_loads(const RotorGeometry& g, OperatingState op, const Atmosphere& air,
                                   const AirfoilModel& airfoil, std::span<const double> x_stations,
                                   double lambda_i, const TrimControls& c, int azimuths,
                                   const std::optional<FlapHinge>& flap) {
  op = with_controls(op, c);
  if (flap) return flapped_trim_revolution(g, op, air, airfoil, x_stations, lambda_i, azimuths, *flap).loads;
  return flapped_revolution(g, op, air, airfoil, x_stations, lambda_i, azimuths, 0.0, {}).loads;
}

TrimJacobian blade_element_trim_jacobian(const RotorGeometry& g, const OperatingState& op,
                                         const Atmosphere& air, const AirfoilModel& airfoil,
                                         std::span<const double> x_stations, double lambda_i,
                                         const TrimControls& c, int azimuths,
                                         const std::optional<FlapHinge>& flap) {
  TrimJacobian j{};
  for (int col = 0; col < 3; ++col) {
    TrimControls up = c, down = c;
    control(up, col) += kDifferenceStep;
    control(down, col) -= kDifferenceStep;
    const TrimLoads lu =
        blade_element_trim_loads(g, op, air, airfoil, x_stations, lambda_i, up, azimuths, flap);
    const TrimLoads ld =
        blade_element_trim_loads(g, op, air, airfoil, x_stations, lambda_i, down, azimuths, flap);
    for (int row = 0; row < 3; ++row) j[row][col] = (load(lu, row) - load(ld, row)) / (2.0 * kDifferenceStep);
  }
  return j;
}

namespace {

/// The inverse of j; false (inv untouched) when j is singular.
bool invert(const TrimJacobian& j, std::array<std::array<double, 3>, 3>& inv) {
  Eigen::Matrix3d a;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) a(row, col) = j[row][col];
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
  if (lu.rank() < 3) return false;
  const Eigen::Matrix3d b = lu.inverse();
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) inv[row][col] = b(row, col);
  return true;
}

}  // namespace

TrimController::TrimController(const TrimSettings& s, const TrimJacobian& j, const TrimControls& start)
    : s_(s), j_(j), c_(start), start_(start) {
  if (!invert(j_, inverse_))
    throw std::invalid_argument("trim: the controls do not move every trimmed load (singular sensitivity)");
}

// The measuring updates: base loads at the start, then one control stepped at a time; true while the
// controls are still being stepped.
bool TrimController::measuring(const TrimLoads& measured) {
  if (!s_.measure_sensitivity || measured_ >= 3) return false;
  if (updates_ == 0) {
    base_ = measured;
  } else {
    for (int row = 0; row < 3; ++row)
      j_[row][measured_] = (load(measured, row) - load(base_, row)) / s_.measure_step;
    ++measured_;
    if (measured_ == 3) {
      std::array<std::array<double, 3>, 3> inv{};
      if (invert(j_, inv)) inverse_ = inv;
      return false;  // the Newton step from here on
    }
  }
  c_ = start_;
  control(c_, measured_) += s_.measure_step;
  ++updates_;
  return true;
}

bool TrimController::update(const TrimLoads& measured) {
  error_ = {measured.thrust - s_.target.thrust, measured.flap_1c - s_.target.flap_1c,
            measured.flap_1s - s_.target.flap_1s};
  converged_ = std::abs(error_.thrust) <= s_.thrust_tolerance &&
               std::abs(error_.flap_1c) <= s_.moment_tolerance &&
               std::abs(error_.flap_1s) <= s_.moment_tolerance;
  if (stepped_) learn(measured);
  stepped_ = false;
  if (converged_) return true;
  if (measuring(measured)) return false;
  std::array<double, 3> step{};
  double largest = 0.0;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) step[row] -= s_.relaxation * inverse_[row][col] * load(error_, col);
    largest = std::max(largest, std::abs(step[row]));
  }
  const double scale = largest > s_.max_change ? s_.max_change / largest : 1.0;
  for (int m = 0; m < 3; ++m) control(step_, m) = scale * step[m], control(c_, m) += scale * step[m];
  before_ = measured;
  stepped_ = true;
  ++updates_;
  return false;
}

// Broyden's update J += (dL - J dc) dc^T / (dc^T dc) from the last Newton step dc and the change dL of
// the loads it caused, when the step was large enough for dL to stand out of the loads' noise.
void TrimController::learn(const TrimLoads& measured) {
  if (!s_.secant_update) return;
  const double tolerance[3] = {s_.thrust_tolerance, s_.moment_tolerance, s_.moment_tolerance};
  double signal = 0.0, dc2 = 0.0, predicted[3] = {0, 0, 0};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) predicted[row] += j_[row][col] * control(step_, col);
    signal = std::max(signal, std::abs(predicted[row]) / tolerance[row]);
    dc2 += control(step_, row) * control(step_, row);
  }
  if (signal < s_.secant_signal || !(dc2 > 0)) return;
  TrimJacobian j = j_;
  for (int row = 0; row < 3; ++row) {
    const double miss = load(measured, row) - load(before_, row) - predicted[row];
    for (int col = 0; col < 3; ++col) j[row][col] += miss * control(step_, col) / dc2;
  }
  std::array<std::array<double, 3>, 3> inv{};
  if (invert(j, inv)) j_ = j, inverse_ = inv;
}

TrimController::State TrimController::state() const {
  return {j_, c_, start_, error_, base_, measured_, converged_, updates_, step_, before_, stepped_};
}

void TrimController::restore(const State& s) {
  if (s.measured < 0 || s.measured > 3 || s.updates < 0 || s.updates < s.measured)
    throw std::invalid_argument("trim state: " + std::to_string(s.measured) + " measured columns after " +
                                std::to_string(s.updates) + " updates is not a state of this trim");
  // The steps use the state's sensitivity once it is in use: the model's, or a completed measurement.
  // While measuring, and after a measurement that came out singular, the model's inverse (this
  // controller's own) stays in use, as in the uninterrupted run.
  std::array<std::array<double, 3>, 3> inv = inverse_;
  if (!s_.measure_sensitivity) {
    if (!invert(s.sensitivity, inv)) throw std::invalid_argument("trim state: its sensitivity is singular");
  } else if (s.measured == 3) {
    invert(s.sensitivity, inv);
  }
  j_ = s.sensitivity;
  inverse_ = inv;
  c_ = s.controls;
  start_ = s.start;
  error_ = s.error;
  base_ = s.base;
  measured_ = s.measured;
  converged_ = s.converged;
  updates_ = s.updates;
  step_ = s.step;
  before_ = s.before;
  stepped_ = s.stepped;
}

}  // namespace rotor::flow
