#include "rotor/flow/rotor_kinematics.hpp"

#include <cmath>

namespace rotor::flow {

double RotorGeometry::chord_at(double x) const { return chord_distribution ? chord_distribution(x) : chord; }

double RotorGeometry::twist_at(double x) const {
  return linear_twist * (x - 0.75) + (twist ? twist(x) : 0.0);
}

double RotorGeometry::local_solidity(double x) const {
  return blade_count * chord_at(x) / (kRotorAeroPi * radius);
}

double OperatingState::mu_x() const { return mu * std::cos(shaft_tilt); }
double OperatingState::mu_z() const { return mu * std::sin(shaft_tilt) + climb_ratio; }

double SectionVelocity::normal_speed() const { return std::hypot(u_t, u_p); }
double SectionVelocity::inflow_angle() const { return std::atan2(u_p, u_t); }

double blade_pitch(const RotorGeometry& g, const OperatingState& op, double x, double psi) {
  return op.theta0 + op.theta1c * std::cos(psi) + op.theta1s * std::sin(psi) + g.twist_at(x);
}

SectionVelocity section_velocity(const RotorGeometry& g, const OperatingState& op, double r, double psi,
                                 const SectionMotion& m, double inflow_velocity) {
  const double tip_speed = op.omega * g.radius;
  // Air velocity relative to the section in the hub rotating frame: free stream minus the section
  // velocity (rotation at the hub-plane radius r cos beta_p along +y, elastic rates).
  const double vx = op.mu_x() * tip_speed * std::cos(psi);
  const double vy =
      -(op.omega * r * std::cos(g.precone) + op.mu_x() * tip_speed * std::sin(psi) + m.lag_rate);
  const double vz = -(op.mu_z() * tip_speed + inflow_velocity + m.flap_rate);

  const double beta = g.precone + m.flap_slope;
  const double zeta = m.lag_slope;
  const double cb = std::cos(beta), sb = std::sin(beta), cz = std::cos(zeta), sz = std::sin(zeta);
  // local frame: x' along the deflected axis, y' toward the LE, z' the section normal
  const double xp[3] = {cb * cz, cb * sz, sb};
  const double yp[3] = {-sz, cz, 0.0};
  const double zp[3] = {-sb * cz, -sb * sz, cb};

  SectionVelocity s;
  s.u_r = vx * xp[0] + vy * xp[1] + vz * xp[2];
  s.u_t = -(vx * yp[0] + vy * yp[1] + vz * yp[2]);
  s.u_p = -(vx * zp[0] + vy * zp[1] + vz * zp[2]);
  s.pitch = blade_pitch(g, op, r / g.radius, psi) + m.elastic_twist;
  s.flap_angle = beta;
  s.lag_angle = zeta;
  // the cyclic turning with the azimuth, the elastic twist rate, and Omega z . x'
  s.pitch_rate =
      op.omega * (op.theta1s * std::cos(psi) - op.theta1c * std::sin(psi)) + m.twist_rate + op.omega * sb;
  return s;
}

bool in_reverse_flow(const OperatingState& op, double x, double psi) {
  return x + op.mu_x() * std::sin(psi) < 0.0;
}

}  // namespace rotor::flow
