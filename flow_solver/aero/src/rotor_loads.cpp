#include "rotor/flow/rotor_loads.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rotor::flow {

double integrate_trapezoid(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw std::invalid_argument("integrate_trapezoid: x and y differ in size");
  double s = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (!(x[i] > x[i - 1]))
      throw std::invalid_argument("integrate_trapezoid: stations must be strictly increasing (index " +
                                  std::to_string(i) + ")");
    s += 0.5 * (y[i] + y[i - 1]) * (x[i] - x[i - 1]);
  }
  return s;
}

BladeLoadIntegrals integrate_blade(std::span<const double> r, std::span<const double> fy,
                                   std::span<const double> fz) {
  if (r.size() != fy.size() || r.size() != fz.size())
    throw std::invalid_argument("integrate_blade: r, fy and fz must have the same size");
  std::vector<double> rfy(r.size()), rfz(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) {
    rfy[i] = r[i] * fy[i];
    rfz[i] = r[i] * fz[i];
  }
  BladeLoadIntegrals b;
  b.thrust = integrate_trapezoid(r, fz);
  b.torque = -integrate_trapezoid(r, rfy);
  b.flap_moment = integrate_trapezoid(r, rfz);
  return b;
}

RotorLoads rotor_loads_from_totals(double thrust, double torque, double omega, double radius,
                                   double density) {
  RotorLoads l;
  l.thrust = thrust;
  l.torque = torque;
  l.power = omega * torque;
  const double tip = omega * radius;
  const double ref = density * kRotorAeroPi * radius * radius * tip * tip;
  l.ct = thrust / ref;
  l.cq = torque / (ref * radius);
  l.cp = l.power / (ref * tip);
  return l;
}

RotorLoads rotor_loads(std::span<const BladeLoadIntegrals> blades, std::span<const double> psi, double omega,
                       double radius, double density) {
  if (blades.size() != psi.size())
    throw std::invalid_argument("rotor_loads: one azimuth per blade is required");
  double t = 0.0, q = 0.0, ms = 0.0, mc = 0.0;
  for (std::size_t b = 0; b < blades.size(); ++b) {
    t += blades[b].thrust;
    q += blades[b].torque;
    ms += blades[b].flap_moment * std::sin(psi[b]);
    mc += blades[b].flap_moment * std::cos(psi[b]);
  }
  RotorLoads l = rotor_loads_from_totals(t, q, omega, radius, density);
  const double tip = omega * radius;
  const double ref = density * kRotorAeroPi * radius * radius * tip * tip * radius;
  l.c1s = ms / ref;
  l.c1c = mc / ref;
  return l;
}

RotorLoads blade_element_rotor_loads(const RotorGeometry& g, const OperatingState& op, const Atmosphere& air,
                                     const AirfoilModel& airfoil, std::span<const double> x_stations,
                                     double psi,
                                     const std::function<double(double x, double psi)>& lambda_i) {
  const std::size_t n = x_stations.size();
  std::vector<double> r(n), fy(n), fz(n);
  std::vector<BladeLoadIntegrals> blades;
  std::vector<double> psis;
  for (int b = 0; b < g.blade_count; ++b) {
    const double psi_b = psi + 2.0 * kRotorAeroPi * b / g.blade_count;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = x_stations[i];
      r[i] = x * g.radius;
      const SectionVelocity v =
          section_velocity(g, op, r[i], psi_b, {}, lambda_i(x, psi_b) * op.omega * g.radius);
      const BladeElementLoads l = blade_element_loads(v, g.chord_at(x), airfoil, air);
      fy[i] = l.fy;
      fz[i] = l.fz;
    }
    blades.push_back(integrate_blade(r, fy, fz));
    psis.push_back(psi_b);
  }
  return rotor_loads(blades, psis, op.omega, g.radius, air.density);
}

}  // namespace rotor::flow
