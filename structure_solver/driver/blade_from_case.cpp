#include "blade_from_case.hpp"

#include <cmath>
#include <numbers>

namespace rotor::structure_driver {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

structure::SectionTable sections_from_case(const config::Rotor& r) {
  structure::SectionTable t;
  for (const auto& row : r.sections()) {
    structure::SectionProperties p;
    p.mass = row.mass_per_length();
    p.ei_flap = row.ei_flap();
    p.ei_lag = row.ei_lag();
    p.gj = row.gj();
    p.ea = row.ea();
    p.km1 = row.k_m1();
    p.km2 = row.k_m2();
    p.cg_offset = row.cg_offset();
    p.ea_offset = row.elastic_axis_offset();
    p.ka = row.k_a();
    p.pretwist = row.twist_deg() * kDeg;
    t.radius.push_back(row.radius());
    t.sections.push_back(p);
  }
  return t;
}

}  // namespace

structure::BladeDefinition blade_from_case(const config::Case& c, const Overrides& o) {
  const auto& r = c.rotor();
  structure::BladeDefinition b;
  b.root_radius = r.root_radius();
  b.tip_radius = r.radius();
  b.sections = sections_from_case(r);
  b.precone = o.precone_deg.value_or(r.precone_deg()) * kDeg;
  if (r.has_droop() || o.droop_deg) {
    b.droop = o.droop_deg.value_or(r.droop().angle_deg()) * kDeg;
    // Without a droop radius in the case the kink sits at 10 % of the blade length outboard of the root.
    b.droop_radius = r.has_droop() ? r.droop().radius() : r.root_radius() + 0.1 * (r.radius() - r.root_radius());
  }
  b.collective = o.pitch_deg.value_or(c.operating().collective_deg()) * kDeg;
  if (r.root().kind() == config::RootCondition::HINGED)
    b.root = structure::RootCondition::hinged(r.root().flap_spring(), r.root().lag_spring());
  b.elements = o.elements.value_or(c.structure().elements());
  b.rotor_speed = o.rpm ? *o.rpm * 2 * std::numbers::pi / 60 : config::omega_rad_s(c);
  return b;
}

structure::PhysicsOptions physics_from_case(const config::Case& c, const Overrides& o) {
  structure::PhysicsOptions p;
  p.coriolis = o.coriolis.value_or(c.structure().coriolis());
  p.inplane_softening = c.structure().inplane_softening();
  return p;
}

structure::PitchMotion pitch_at(double theta0, double theta1c, double theta1s, double omega, double t) {
  const double psi = omega * t;
  const double cyclic = theta1c * std::cos(psi) + theta1s * std::sin(psi);
  return {theta0 + cyclic, -omega * omega * cyclic};
}

std::optional<structure::PitchMotion> case_pitch(const config::Case& c, double theta0, double omega,
                                                 double t) {
  constexpr double kRad = std::numbers::pi / 180;
  const auto& o = c.operating();
  if (o.cyclic_cos_deg() == 0 && o.cyclic_sin_deg() == 0) return std::nullopt;
  return pitch_at(theta0, o.cyclic_cos_deg() * kRad, o.cyclic_sin_deg() * kRad, omega, t);
}

}  // namespace rotor::structure_driver
