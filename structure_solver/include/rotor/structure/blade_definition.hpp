#pragma once
// Input of the structure model: the blade, its root condition, its geometry and the rotor speed.

#include "rotor/structure/section_properties.hpp"

namespace rotor::structure {

// Root of the beam at radius root_radius. Clamped (hingeless) unless a hinge is set. A hinge frees the
// root rotation about the hub y axis (flap hinge, theta_y) or the hub z axis (lag hinge, theta_z); the
// hinge offset is the root radius. Optional springs [N m/rad] restrain the hinge rotations. Root
// translations and the root pitch (theta_x, a stiff pitch link) are always held.
struct RootCondition {
  bool flap_hinge = false;
  bool lag_hinge = false;
  double flap_spring = 0.0;
  double lag_spring = 0.0;

  static RootCondition clamped() { return {}; }
  static RootCondition hinged(double flap_spring = 0.0, double lag_spring = 0.0) {
    return {true, true, flap_spring, lag_spring};
  }
};

// Geometry: the blade reference axis leaves the root at (root_radius, 0, 0) coned up by `precone` (rotation
// about -y). The section is pitched by `collective` (+ table pretwist) about the reference axis (nose up
// positive). Outboard of `droop_radius` the blade is kinked down by `droop` about the pitched chord
// direction: the droop sits outboard of the pitch bearing, so it turns with the pitch (pitch-flap and
// pitch-lag kinematic coupling). Angles in radians.
struct BladeDefinition {
  double root_radius = 0.0;  // e [m]: clamp or hinge radius
  double tip_radius = 0.0;   // R [m]
  SectionTable sections;
  double precone = 0.0;       // beta_p [rad], positive up
  double droop = 0.0;         // [rad], positive down
  double droop_radius = 0.0;  // spanwise station of the droop kink [m]; used only when droop != 0
  double collective = 0.0;    // theta_0 [rad], nose up positive
  RootCondition root;
  int elements = 8;
  double rotor_speed = 0.0;  // Omega [rad/s] about +z

  double length() const { return tip_radius - root_radius; }

  // Throws std::invalid_argument naming the field and the fix.
  void validate() const;
};

}  // namespace rotor::structure
