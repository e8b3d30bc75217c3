#include "aero_case.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace rotor::flow_driver {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// Uniform momentum (Glauert) inflow ratio of a rotor at thrust coefficient ct and advance ratio mu,
/// shaft tilt alpha [rad] forward: lambda = mu tan(alpha) + ct / (2 sqrt(mu^2 + lambda^2)).
double momentum_inflow(double ct, double mu, double alpha) {
  double lambda = std::sqrt(0.5 * ct) + mu * std::tan(alpha);
  for (int it = 0; it < 100; ++it)
    lambda = 0.5 * lambda + 0.5 * (mu * std::tan(alpha) + ct / (2.0 * std::hypot(mu, lambda)));
  return lambda;
}

/// rho pi R^2 (Omega R)^2 [N]
double disc_thrust_scale(const config::Case& c) {
  const double R = c.rotor().radius(), omega_r = config::omega_rad_s(c) * R;
  return c.atmosphere().density() * std::numbers::pi * R * R * omega_r * omega_r;
}

}  // namespace

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  const double w = (at - x[hi - 1]) / (x[hi] - x[hi - 1]);
  return (1 - w) * y[hi - 1] + w * y[hi];
}

flow::RotorGeometry geometry_of(const config::Case& c) {
  flow::RotorGeometry geo;
  geo.blade_count = c.rotor().blades();
  geo.radius = c.rotor().radius();
  geo.chord = c.rotor().chord();
  geo.precone = c.rotor().precone_deg() * kDeg;
  std::vector<double> tx, tw;
  for (const auto& row : c.rotor().sections())
    tx.push_back(row.radius() / geo.radius), tw.push_back(row.twist_deg() * kDeg);
  geo.twist = [tx, tw](double x) { return interpolate(tx, tw, x); };
  return geo;
}

flow::OperatingState operating_of(const config::Case& c, double omega_rad_s) {
  flow::OperatingState op;
  op.omega = omega_rad_s;
  op.mu = c.operating().advance_ratio();
  op.shaft_tilt = c.operating().shaft_tilt_deg() * kDeg;
  op.theta0 = c.operating().collective_deg() * kDeg;
  op.theta1c = c.operating().cyclic_cos_deg() * kDeg;
  op.theta1s = c.operating().cyclic_sin_deg() * kDeg;
  return op;
}

flow::Atmosphere atmosphere_of(const config::Case& c) {
  flow::Atmosphere air;
  air.density = c.atmosphere().density();
  air.speed_of_sound = c.atmosphere().speed_of_sound();
  return air;
}

flow::AirfoilModel section_polar(const config::Case& c) {
  flow::AirfoilModel a;
  a.cd0 = c.flow().profile_drag().cd0();
  a.drag_k = c.flow().profile_drag().drag_k();
  return a;
}

flow::TrimSettings trim_settings_of(const config::Case& c) {
  const config::Trim& t = c.operating().trim();
  flow::TrimSettings ts;
  ts.target.thrust = t.has_ct() ? t.ct() * disc_thrust_scale(c) : t.thrust_n();
  ts.target.flap_1c = t.flap_moment_cos_nm();
  ts.target.flap_1s = t.flap_moment_sin_nm();
  ts.thrust_tolerance = t.tolerance() * ts.target.thrust;
  ts.moment_tolerance = t.tolerance() * ts.target.thrust * 0.75 * c.rotor().radius() / c.rotor().blades();
  ts.relaxation = t.relaxation();
  ts.max_change = t.max_change_deg() * kDeg;
  ts.measure_sensitivity = t.sensitivity() == config::Trim::MEASURED;
  ts.measure_step = t.measure_step_deg() * kDeg;
  ts.secant_update = t.secant_update();
  return ts;
}

std::optional<flow::FlapHinge> trim_flap_hinge_of(const config::Case& c) {
  const config::Trim& t = c.operating().trim();
  if (t.sensitivity() != config::Trim::FLAPPING_MODEL) return std::nullopt;
  std::vector<double> rs, ms;
  for (const auto& row : c.rotor().sections())
    rs.push_back(row.radius()), ms.push_back(row.mass_per_length());
  // midpoint sums of the mass's first and second moments about the hinge
  const double e = c.rotor().root_radius(), length = c.rotor().radius() - e;
  constexpr int kCells = 400;
  double first = 0.0, second = 0.0;
  for (int i = 0; i < kCells; ++i) {
    const double s = (i + 0.5) * length / kCells, dm = interpolate(rs, ms, e + s) * length / kCells;
    first += dm * s;
    second += dm * s * s;
  }
  flow::FlapHinge h{e, 1.0, second};
  if (t.has_flap_frequency_per_rev()) {
    h.frequency = t.flap_frequency_per_rev();
  } else {  // a hinged root (the validator requires the frequency of a clamped one)
    const double omega = config::omega_rad_s(c);
    h.frequency =
        std::sqrt(1.0 + e * first / second + c.rotor().root().flap_spring() / (second * omega * omega));
  }
  return h;
}

flow::TrimJacobian trim_jacobian_of(const config::Case& c, TrimBlade blade) {
  std::vector<double> x;
  const double x0 = c.rotor().root_radius() / c.rotor().radius();
  for (int i = 0; i <= 40; ++i) x.push_back(x0 + (1.0 - x0) * i / 40.0);
  const flow::OperatingState op = operating_of(c, config::omega_rad_s(c));
  const double ct = trim_settings_of(c).target.thrust / disc_thrust_scale(c);
  const double lambda = momentum_inflow(ct, op.mu, op.shaft_tilt) - op.mu * std::tan(op.shaft_tilt);
  return flow::blade_element_trim_jacobian(geometry_of(c), op, atmosphere_of(c), section_polar(c), x, lambda,
                                           {op.theta0, op.theta1c, op.theta1s}, 72,
                                           blade == TrimBlade::kRigid ? std::nullopt : trim_flap_hinge_of(c));
}

}  // namespace rotor::flow_driver
