// Case file -> inputs of the full-potential solver, for rotor-flow. The only code of the flow driver that
// reads the protobuf case; rotor::flow itself never sees it.
//
// Non-dimensionalisation (rotor/flow/types.hpp): lengths by the chord c, speeds by a_inf, time by c / a_inf.
// So the tip radius is R / c, the rotation rate Omega c / a_inf = M_tip / (R / c), and an azimuth step
// dpsi [rad] is the time step dt = dpsi / omega_nd.
// Frames (DESIGN.md §3): hub rotating frame, x radial along the pitch axis, y toward the leading edge,
// z up (thrust +z), rotation about +z; psi = 0 with the blade downstream, the free stream along the
// inertial +X. The 2-D mode puts the section in the y-z plane moving toward +y.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "aero_case.hpp"
#include "rotor/config/case_file.hpp"
#include "rotor/flow/grid.hpp"
#include "rotor/flow/grid_motion.hpp"
#include "rotor/flow/inflow.hpp"
#include "rotor/flow/potential_solver.hpp"
#include "rotor/flow/prescribed_wake.hpp"
#include "rotor/flow/section_aero.hpp"
#include "rotor/flow/trim.hpp"

namespace rotor::flow_driver {

enum class Mode { kAirfoil2D, kHover, kForwardFlight };
const char* to_string(Mode m);
/// 2-D when the case has flow.airfoil_2d (it then has no rotor), forward flight when advance_ratio > 0.
Mode mode_of(const config::Case& c);

/// Command-line overrides of the case. rpm and tip_mach are the two arms of the oneof operating.speed:
/// giving one clears the other.
struct Overrides {
  std::optional<double> rpm, tip_mach, collective_deg, advance_ratio;
  /// on: flow.inflow.model BEM in hover, DREES in forward flight (when the case has NONE); off: NONE
  std::optional<bool> inflow;
  std::optional<int> steps;        ///< numerics.hover_steps (rotor) or airfoil_2d.max_iterations (2-D)
  std::optional<int> revolutions;  ///< numerics.forward_revolutions (forward flight)
};

/// Applies the overrides to the case (the result is the effective case written to case.pbtxt).
/// @throws std::invalid_argument naming the option when it does not apply to this kind of case.
void apply_overrides(config::Case& c, const Overrides& o);

/// What rotor-flow cannot run although the schema accepts it (features not yet supported, grid sizes the
/// generators need). Every problem names the field and a fix; empty when the case can run.
std::vector<config::Problem> driver_problems(const config::Case& c);

/// Warnings for inputs that are accepted but only approximately modelled (e.g. droop).
std::vector<std::string> driver_warnings(const config::Case& c);

/// Chordwise plane of the grid from flow.grid: ni = chordwise (raised by one when even, since the
/// surface node count ni - 2 n_wake must be odd), n_wake ~ ni / 4, nj = normal, far field =
/// outer_boundary_chords, first cell 0.004 * 41 / nj chords (0.004 on the 41-point validation grid).
flow::CGridSpec section_spec(const config::Grid& g);

struct AirfoilSetup {
  flow::CGridSpec spec;
  double mach = 0.0;
  double alpha_rad = 0.0;
  std::string airfoil;
  flow::FrameMotion frame;  ///< hub_velocity = (0, M, 0): the section flies toward its leading edge
  flow::SolverOptions options;
  int max_iterations = 50;
  double tolerance = 1e-8;  ///< on residual_l2 relative to the first iteration
  double chord_m = 1.0, a_inf = 340.29, rho_inf = 1.225;
};
AirfoilSetup airfoil_setup(const config::Case& c);

/// Induced inflow applied by transpiration (flow.inflow.model). kBem is the hover table computed once
/// before the march; kDrees and kPittPeters are driven by the computed rotor loads as the march goes
/// (flow_inflow.hpp), in the hover start at mu = 0 too, so the forward-flight revolution starts from
/// the same model's hover inflow. kPrescribedWake starts from the BEM table and is replaced by the
/// partial inflow of a prescribed wake each time the hover settles (flow_inflow.hpp).
enum class InflowModel { kNone, kBem, kDrees, kPittPeters, kPrescribedWake };
const char* to_string(InflowModel m);

struct RotorSetup {
  flow::BladeGridSpec spec;  ///< lengths in chords, twist includes collective (and the inflow correction)
  std::string airfoil;
  flow::FrameMotion frame;  ///< hover frame (forward flight adds hub_velocity each step)
  flow::SolverOptions options;
  int blades = 2;
  double radius_m = 1.0, chord_m = 0.1, a_inf = 340.29, rho_inf = 1.225;
  double omega_rad_s = 0.0, tip_mach = 0.0, omega_nd = 0.0;
  double dpsi_rad = 0.0;  ///< azimuth per time step
  double advance_ratio = 0.0, shaft_tilt_rad = 0.0;
  /// rotor.precone_deg: the blade grid (built flat along +x) is coned by it about the hub centre
  /// (flow::cone_blade_grid), and the blade elements take it too (geometry.precone).
  double precone_rad = 0.0;
  int hover_steps = 2000;
  int forward_revolutions = 1;         ///< numerics.forward_revolutions
  double periodicity_tolerance = 0.0;  ///< numerics.forward_periodicity_tolerance (0: all revolutions)
  double thrust_tolerance = 1e-3, residual_tolerance = 1e-8;
  double thrust_window_rad = 0.5235987755982988;  ///< azimuth window of the hover stop test (30 deg)
  double spin_up_time = 0.0;  ///< duration of the hover start-up ramp of the rotor speed (nd time)
  /// Cyclic pitch theta1c, theta1s [rad]: the grid (built at the collective) is re-pitched every step.
  double cyclic_cos_rad = 0.0, cyclic_sin_rad = 0.0;
  /// flow.elastic_motion in the grid motion's units (chords, rad): steady + cos psi + sin psi parts at
  /// the same stations (the harmonic lists empty or of the steady list's size); empty: rigid blade.
  std::vector<flow::ElasticStation> elastic_steady, elastic_cos, elastic_sin;
  InflowModel inflow = InflowModel::kNone;
  /// kBem: hover inflow angle phi_i(r) (BEM with Prandtl tip loss), rotor.root_radius .. tip; else empty.
  std::vector<double> inflow_r_m, inflow_angle_rad;
  double bem_ct = 0.0;  ///< C_T of the BEM solution that gave the inflow (0 without inflow)
  /// kPrescribedWake: length of the CFD planar wake cut behind the quarter chord [m] (the grid's far
  /// field, flow.grid.outer_boundary_chords), which sets the own near wake left out of the inflow.
  double wake_cut_length_m = 0.0;
  /// kPrescribedWake: flow.inflow.prescribed_wake (measured geometry overrides, core, relaxation).
  struct Wake {
    /// replace Landgrebe's when given
    std::optional<double> k1, contraction_lambda, sheet_k_root, sheet_k_tip;
    /// tabulated tip-vortex r/R and z/R against the age [rad]; empty: Landgrebe's (or the above)
    flow::WakeCurve tip_radius, tip_height;
    double tip_core_chords = 0.05, relaxation = 0.6;
    int max_updates = 12;
  } wake;
  /// flow.profile_drag: the section polar of the blade elements and the profile drag added to the CFD
  /// sections (when profile_drag).
  flow::AirfoilModel polar;
  bool profile_drag = true;
  /// The same blade for the quasi-steady blade-element loads inboard of the root plane (blade_loads.hpp):
  /// chord, table twist and the precone of the CFD grid, so the two agree at the blend.
  flow::RotorGeometry geometry;
  flow::OperatingState operating;  ///< full rotor speed, collective, cyclic, mu, shaft tilt
  double root_radius_m = 0.0;      ///< rotor.root_radius: inboard end of the loaded blade
  /// Radii of the section-load columns of history.csv: flow.load_stations, or 0.5, 0.75, 0.9 R.
  std::vector<double> history_stations_m;
  /// operating.trim (forward flight): targets and tolerances, the blade-element sensitivity of the case's
  /// rotor about its starting controls (uniform momentum inflow at the target thrust), and the budget.
  struct Trim {
    flow::TrimSettings settings;
    flow::TrimJacobian jacobian{};
    int max_revolutions = 12;
  };
  std::optional<Trim> trim;
};
/// @throws std::runtime_error when the BEM inflow does not converge.
RotorSetup rotor_setup(const config::Case& c);
/// The hover BEM induced inflow ratio lambda_i = x tan phi_i(x) at x = r/R (0 without the table).
double bem_lambda_i(const RotorSetup& r, double x);
/// Induced velocity per spanwise station of grid g (nd, blade axes) from the hover BEM inflow angle:
/// (0, 0, -scale Omega r tan phi_i(r)) on the blade stations, zero elsewhere; empty without inflow.
/// scale follows the rotor speed during the spin-up ramp.
std::vector<flow::Vec3> induced_velocity(const RotorSetup& r, const flow::Grid& g, double scale);

/// Velocity of the hub relative to still air in blade axes at azimuth psi [rad] (nd): the free stream
/// mu M_tip blows along the inertial +X = cos(psi) x - sin(psi) y (blade axes), tilted by the shaft angle
/// so that it passes down through the disc; the hub moves against it.
flow::Vec3 hub_velocity(const RotorSetup& s, double psi);

}  // namespace rotor::flow_driver
