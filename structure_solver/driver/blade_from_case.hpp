// The case file's rotor and structure sections as a structure-solver BladeDefinition (the drivers'
// bridge between the protobuf schema and the pure library, which never sees protobuf).
#pragma once

#include <optional>

#include "rotor/config/case_file.hpp"
#include "rotor/structure/blade_definition.hpp"
#include "rotor/structure/blade_dynamics.hpp"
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

/// The pitch schedule theta0 + theta1c cos psi + theta1s sin psi [rad] at time t [s], psi = omega t (the
/// coupled run's blade azimuth), with its acceleration, for BladeDynamics::set_pitch.
structure::PitchMotion pitch_at(double theta0, double theta1c, double theta1s, double omega, double t);

/// The case's cyclic pitch about collective theta0 [rad] at time t; none when the case has no cyclic
/// (the blade keeps its collective and is never re-pitched).
std::optional<structure::PitchMotion> case_pitch(const config::Case& c, double theta0, double omega,
                                                 double t);

}  // namespace rotor::structure_driver
