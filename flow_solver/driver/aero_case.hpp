// The case file's rotor for the blade-element aerodynamics (rotor_aero): geometry, operating state, air
// and section polar, as rotor-flow's blade elements, its trim and the blade-element participant take
// them. The only code of rotor_aero's users that reads the protobuf case for it.
#pragma once

#include <optional>
#include <vector>

#include "rotor/config/case_file.hpp"
#include "rotor/flow/rotor_kinematics.hpp"
#include "rotor/flow/section_aero.hpp"
#include "rotor/flow/trim.hpp"

namespace rotor::flow_driver {

/// Linear interpolation in a strictly increasing table (x, y), held constant outside it.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at);

/// Uniform chord, the rotor.sections twist table (linear in r/R, held beyond it), precone.
flow::RotorGeometry geometry_of(const config::Case& c);
/// Rotor speed omega_rad_s, advance ratio, shaft tilt, collective and cyclic of the case.
flow::OperatingState operating_of(const config::Case& c, double omega_rad_s);
flow::Atmosphere atmosphere_of(const config::Case& c);
/// flow.profile_drag's polar (cd0, drag_k) on the blade-element airfoil model's defaults.
flow::AirfoilModel section_polar(const config::Case& c);

/// operating.trim's targets and tolerances: the thrust (thrust_n, or ct on rho pi R^2 (Omega R)^2),
/// the flap-moment harmonics, tolerance x thrust and tolerance x thrust x 0.75 R / N_b, relaxation and
/// the step limit.
flow::TrimSettings trim_settings_of(const config::Case& c);
/// operating.trim.sensitivity FLAPPING_MODEL's hinge: at rotor.root_radius, the inertia
/// int m (r - e)^2 dr of rotor.sections' masses, and flap_frequency_per_rev, or for a HINGED root left
/// without it nu^2 = 1 + e S / I + K / (I Omega^2) (S = int m (r - e) dr, K the flap spring). Empty for
/// the other sensitivities.
std::optional<flow::FlapHinge> trim_flap_hinge_of(const config::Case& c);
enum class TrimBlade { kCase, kRigid };
/// The sensitivity of the case's blade-element rotor (root to tip, its polar) about the case's
/// controls, in the uniform momentum (Glauert) inflow of the target thrust. The blade flaps about
/// trim_flap_hinge_of when the case asks for FLAPPING_MODEL, unless `blade` is kRigid (rotor-flow's
/// own blade).
flow::TrimJacobian trim_jacobian_of(const config::Case& c, TrimBlade blade = TrimBlade::kCase);

}  // namespace rotor::flow_driver
