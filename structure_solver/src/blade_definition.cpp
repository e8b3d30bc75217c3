#include "rotor/structure/blade_definition.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rotor::structure {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("BladeDefinition: " + what);
}

}  // namespace

void BladeDefinition::validate() const {
  constexpr double kHalfPi = 0.5 * std::numbers::pi;
  require(std::isfinite(root_radius) && root_radius >= 0.0, "root_radius must be >= 0 [m]");
  require(std::isfinite(tip_radius) && tip_radius > root_radius,
          "tip_radius must be greater than root_radius [m]");
  require(elements >= 1, "elements must be >= 1");
  require(std::isfinite(rotor_speed), "rotor_speed must be finite [rad/s]");
  require(std::abs(precone) < kHalfPi, "precone must be within +-90 deg (radians in code)");
  require(std::abs(droop) < kHalfPi, "droop must be within +-90 deg (radians in code)");
  require(std::abs(collective) < kHalfPi, "collective must be within +-90 deg (radians in code)");
  if (droop != 0.0) {
    require(droop_radius > root_radius && droop_radius < tip_radius,
            "droop_radius must lie strictly between root_radius and tip_radius when droop != 0");
    require(elements >= 2, "elements must be >= 2 with droop (a node sits at the kink)");
  }
  require(root.flap_spring >= 0.0 && root.lag_spring >= 0.0, "root hinge springs must be >= 0 [N m/rad]");
  sections.validate();
}

}  // namespace rotor::structure
