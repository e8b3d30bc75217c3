#pragma once
// Spanwise section-property tables and their piecewise-linear interpolation.

#include <vector>

namespace rotor::structure {

// Properties of one blade section. SI units. Offsets are chordwise distances measured from the pitch axis,
// positive toward the leading edge, in the section's own (pitched) chord direction.
struct SectionProperties {
  double mass = 0.0;       // m [kg/m], mass per unit span
  double ei_flap = 0.0;    // EI about the chord line (out-of-plane bending at zero pitch) [N m^2]
  double ei_lag = 0.0;     // EI about the normal to the chord (in-plane bending at zero pitch) [N m^2]
  double gj = 0.0;         // torsional stiffness [N m^2]
  double ea = 0.0;         // axial stiffness [N]
  double km1 = 0.0;        // mass radius of gyration about the chord line (thickness direction) [m]
  double km2 = 0.0;        // mass radius of gyration about the normal to the chord (chord direction) [m]
  double cg_offset = 0.0;  // centre of mass ahead of the pitch axis [m]
  double ea_offset = 0.0;  // elastic axis ahead of the pitch axis [m]
  double ka = 0.0;         // polar radius of gyration of the tension-carrying area [m] (trapeze effect)
  double pretwist = 0.0;   // built-in twist, nose up positive [rad], added to the collective pitch

  // Radii of gyration are about the centre of mass; the polar inertia about the c.g. is m (km1^2 + km2^2).
  double polar_inertia() const { return mass * (km1 * km1 + km2 * km2); }
};

// Columns of section properties at increasing spanwise stations `radius` [m] (distance from the shaft
// along the undeformed blade reference axis). One station means uniform properties. Between stations the
// properties are interpolated linearly; outside the table the end values are held.
struct SectionTable {
  std::vector<double> radius;
  std::vector<SectionProperties> sections;

  static SectionTable uniform(const SectionProperties& p);

  // Throws std::invalid_argument naming the offending field and station.
  void validate() const;
  SectionProperties at(double r) const;
};

}  // namespace rotor::structure
