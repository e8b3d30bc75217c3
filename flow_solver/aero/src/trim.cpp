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

TrimLoads blade_element_trim_loads(const RotorGeometry& g, OperatingState op, const Atmosphere& air,
                                   const AirfoilModel& airfoil, std::span<const double> x_stations,
                                   double lambda_i, const TrimControls& c, int azimuths) {
  op = with_controls(op, c);
  const std::size_t ns = x_stations.size();
  std::vector<double> r(ns), fy(ns), fz(ns), psi(azimuths), thrust(azimuths), moment(azimuths);
  for (std::size_t i = 0; i < ns; ++i) r[i] = x_stations[i] * g.radius;
  for (int n = 0; n < azimuths; ++n) {
    psi[n] = 2.0 * kRotorAeroPi * n / azimuths;
    for (std::size_t i = 0; i < ns; ++i) {
      const SectionVelocity v = section_velocity(g, op, r[i], psi[n], {}, lambda_i * op.omega * g.radius);
      const BladeElementLoads l = blade_element_loads(v, g.chord_at(x_stations[i]), airfoil, air);
      fy[i] = l.fy;
      fz[i] = l.fz;
    }
    const BladeLoadIntegrals b = integrate_blade(r, fy, fz);
    thrust[n] = b.thrust;
    moment[n] = b.flap_moment;
  }
  return revolution_trim_loads(psi, thrust, moment, g.blade_count);
}

TrimJacobian blade_element_trim_jacobian(const RotorGeometry& g, const OperatingState& op,
                                         const Atmosphere& air, const AirfoilModel& airfoil,
                                         std::span<const double> x_stations, double lambda_i,
                                         const TrimControls& c, int azimuths) {
  TrimJacobian j{};
  for (int col = 0; col < 3; ++col) {
    TrimControls up = c, down = c;
    control(up, col) += kDifferenceStep;
    control(down, col) -= kDifferenceStep;
    const TrimLoads lu = blade_element_trim_loads(g, op, air, airfoil, x_stations, lambda_i, up, azimuths);
    const TrimLoads ld = blade_element_trim_loads(g, op, air, airfoil, x_stations, lambda_i, down, azimuths);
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
  if (converged_) return true;
  if (measuring(measured)) return false;
  std::array<double, 3> step{};
  double largest = 0.0;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) step[row] -= s_.relaxation * inverse_[row][col] * load(error_, col);
    largest = std::max(largest, std::abs(step[row]));
  }
  const double scale = largest > s_.max_change ? s_.max_change / largest : 1.0;
  for (int m = 0; m < 3; ++m) control(c_, m) += scale * step[m];
  ++updates_;
  return false;
}

TrimController::State TrimController::state() const {
  return {j_, c_, start_, error_, base_, measured_, converged_, updates_};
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
}

}  // namespace rotor::flow
