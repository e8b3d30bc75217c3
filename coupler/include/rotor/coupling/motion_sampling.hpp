// Blade motion at an arbitrary radius from a BladeMotion message (DESIGN.md §4): cubic Hermite in the
// bending displacements v, w with their slopes (v' = theta_z, w' = -theta_y), linear in axial displacement and
// twist; the rates likewise. Stations outside the message's range take the end values.
#pragma once

#include "rotor/coupling/messages.hpp"

namespace rotor::coupling {

struct MotionSample {
  double r = 0;
  double u = 0, v = 0, w = 0, twist = 0;      ///< [m], [rad]
  double du = 0, dv = 0, dw = 0, dtwist = 0;  ///< [m/s], [rad/s]
  double w_slope = 0, v_slope = 0;            ///< w' = dw/dr, v' = dv/dr [-]
};

/// @pre m.r_m increasing with at least two stations.
MotionSample sample_motion(const BladeMotion& m, double r);

}  // namespace rotor::coupling
