// The case file's rotor and structure sections as a structure-solver BladeDefinition (the drivers'
// bridge between the protobuf schema and the pure library, which never sees protobuf).
#pragma once

#include <optional>

#include "rotor/config/case_file.hpp"
#include "rotor/structure/blade_definition.hpp"
#include "rotor/structure/element.hpp"

namespace rotor::structure_driver {

/// Command-line overrides of the case (degrees as in case files).
struct Overrides {
  std::optional<double> rpm, precone_deg, droop_deg, pitch_deg;
  std::optional<int> elements;
  std::optional<bool> coriolis;
};

structure::BladeDefinition blade_from_case(const config::Case& c, const Overrides& o = {});
structure::PhysicsOptions physics_from_case(const config::Case& c, const Overrides& o = {});

}  // namespace rotor::structure_driver
