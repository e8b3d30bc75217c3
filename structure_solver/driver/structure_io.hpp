// Conversions between the structure solver's values and the coupling messages and case settings.
#pragma once

#include "rotor/config/case_file.hpp"
#include "rotor/coupling/messages.hpp"
#include "rotor/structure/blade_dynamics.hpp"

namespace rotor::structure_driver {

/// "flap1", "lag2", "torsion1", "axial1" -> mode id; throws std::invalid_argument naming the field otherwise.
structure::ModeId parse_mode_name(const std::string& name);

/// Time step, Newmark parameters and damping targets of the case (coupling step, structure.damping).
structure::DynamicsOptions dynamics_from_case(const config::Case& c);

structure::SectionalLoads to_sectional(const coupling::BladeLoads& f);
coupling::BladeMotion to_message(const structure::NodeMotion& m, double time_s);

/// Zero loads over the blade (for the state at rest before the first loads arrive).
structure::SectionalLoads zero_loads(const structure::BladeDefinition& b);

/// Full integrator state as named vectors of a checkpoint and back.
void save_state(const structure::NewmarkState& s, config::Checkpoint& cp);
structure::NewmarkState load_state(const config::Checkpoint& cp);

}  // namespace rotor::structure_driver
