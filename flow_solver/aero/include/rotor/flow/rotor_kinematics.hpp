#pragma once
// Rotor geometry, operating state and the velocity seen by a blade section.
//
// Frames (DESIGN.md section 3). Hub rotating frame: x radial along the undeformed pitch axis, y in the
// rotor plane toward the leading edge (direction of rotation), z up along the shaft (thrust +z);
// rotation Omega about +z. Azimuth psi = Omega t, psi = 0 with the blade pointing downstream, advancing
// side psi = 90 deg. The free stream of speed mu Omega R blows along the inertial +X (= blade x at
// psi = 0). Shaft tilt alpha_s > 0 tilts the shaft top forward, i.e. upstream toward -X, so that the
// free stream passes DOWN through the disc: in-plane advance ratio mu_x = mu cos(alpha_s), through-disc
// ratio mu_z = mu sin(alpha_s) (+ climb ratio).
//
// Section velocities (all [m/s], AIR relative to the moving section, resolved in the local section frame
// x', y', z' = the hub frame turned by the lag slope zeta about +z and then by the flap angle
// beta = precone + w' so that x' follows the deflected blade axis):
//   U_T  tangential, positive when the air comes at the leading edge (normal rotor flow, U_T = Omega r at
//        mu = 0). U_T = -V_rel . y'.
//   U_P  perpendicular, positive when the air passes DOWN through the disc (inflow, blade flapping up).
//        U_P = -V_rel . z'. The inflow angle is phi = atan2(U_P, U_T); alpha = theta - phi.
//   U_R  radial (spanwise), positive outward along x'. U_R = V_rel . x'.
// To first order: U_T = Omega r cos beta_p + mu_x Omega R sin psi + v_dot + U_R0 v',
//                 U_P = (mu_z Omega R + v_i) + w_dot + U_R0 (beta_p + w'),   U_R0 = mu_x Omega R cos psi.
// r is the span along the undeformed blade axis, coned by beta_p about the hub centre, so the section
// sits at the hub-plane radius r cos beta_p (the flap displacement w is left out of the position).
// Pitch rate: the section turns nose up about x' at Omega (theta1s cos psi - theta1c sin psi) (the
// cyclic) + theta_x_dot + Omega sin beta, the last the rotor's rotation resolved on the tilted blade axis
// (a coned blade's sections pitch like the body of an aircraft in a banked turn); section_aero.hpp takes
// its lift at the three-quarter chord.
// Angles in radians; r, w in m.
#include <functional>

namespace rotor::flow {

inline constexpr double kRotorAeroPi = 3.14159265358979323846;

/// Sea-level defaults of data/model_rotor.md.
struct Atmosphere {
  double density = 1.225;          ///< [kg/m^3]
  double speed_of_sound = 340.29;  ///< [m/s]
};

/// Blade geometry, equal for all blades.
struct RotorGeometry {
  int blade_count = 2;
  double radius = 1.0;   ///< R [m]
  double chord = 0.1;    ///< uniform chord [m] (used when chord_distribution is empty)
  double precone = 0.0;  ///< beta_p [rad], blade axis tilted up from the hub plane
  /// Linear twist [rad per unit r/R]: theta_tw(x) = linear_twist (x - 0.75), so theta0 is the collective
  /// at 0.75 R.
  double linear_twist = 0.0;
  std::function<double(double x)> twist;               ///< optional extra twist [rad] at x = r/R
  std::function<double(double x)> chord_distribution;  ///< optional chord [m] at x = r/R

  [[nodiscard]] double chord_at(double x) const;
  [[nodiscard]] double twist_at(double x) const;
  /// Local solidity sigma(x) = N_b c(x) / (pi R).
  [[nodiscard]] double local_solidity(double x) const;
};

/// Operating state: rotor speed, flight condition and controls. Geometry lives in RotorGeometry.
struct OperatingState {
  double omega = 0.0;        ///< Omega [rad/s], rotation about +z
  double mu = 0.0;           ///< free-stream speed / (Omega R)
  double shaft_tilt = 0.0;   ///< alpha_s [rad], > 0 shaft top tilted upstream (forward)
  double climb_ratio = 0.0;  ///< axial climb speed / (Omega R), air passing down through the disc > 0
  double theta0 = 0.0;       ///< collective [rad] (at 0.75 R when linear_twist is used)
  double theta1c = 0.0;      ///< lateral cyclic [rad]: theta = theta0 + theta1c cos psi + theta1s sin psi
  double theta1s = 0.0;      ///< longitudinal cyclic [rad]

  [[nodiscard]] double mu_x() const;  ///< in-plane advance ratio mu cos(alpha_s)
  [[nodiscard]] double mu_z() const;  ///< through-disc free-stream ratio mu sin(alpha_s) + climb_ratio
};

/// Elastic (or rigid-body) motion of the section, hub rotating frame, DESIGN.md DOF names. The flap
/// displacement w itself does not enter the velocities (rotation is about z and the inflow is taken at
/// the disc plane); its slope and rate do.
struct SectionMotion {
  double flap_slope = 0.0;     ///< w' = dw/dr [-]
  double flap_rate = 0.0;      ///< w_dot [m/s], +z
  double lag_slope = 0.0;      ///< v' = dv/dr [-] (lead positive)
  double lag_rate = 0.0;       ///< v_dot [m/s], +y (toward the leading edge)
  double elastic_twist = 0.0;  ///< theta_x [rad], nose up positive, added to the geometric pitch
  double twist_rate = 0.0;     ///< theta_x_dot [rad/s], nose up
};

struct SectionVelocity {
  double u_t = 0.0;         ///< [m/s], see the file comment
  double u_p = 0.0;         ///< [m/s]
  double u_r = 0.0;         ///< [m/s]
  double pitch = 0.0;       ///< total pitch of the chord about x' [rad], nose up, incl. elastic twist
  double flap_angle = 0.0;  ///< beta = precone + w' [rad] (local frame tilt)
  double lag_angle = 0.0;   ///< zeta = v' [rad]
  /// Nose-up rotation rate of the section about x' relative to still air [rad/s]: the cyclic's
  /// Omega (theta1s cos psi - theta1c sin psi) + theta_x_dot + Omega sin(beta).
  double pitch_rate = 0.0;

  [[nodiscard]] double normal_speed() const;  ///< sqrt(U_T^2 + U_P^2): the speed the section feels
  [[nodiscard]] double inflow_angle() const;  ///< phi = atan2(U_P, U_T) in (-pi, pi]
  [[nodiscard]] bool reverse_flow() const { return u_t < 0.0; }
};

/// Geometric pitch theta(x, psi) = theta0 + theta1c cos psi + theta1s sin psi + twist(x) [rad].
double blade_pitch(const RotorGeometry& g, const OperatingState& op, double x, double psi);

/// Velocity seen by the section at span r [m] (the radius of an unconed blade) and azimuth psi [rad].
/// @param inflow_velocity induced inflow v_i [m/s], positive DOWN through the disc (along -z).
SectionVelocity section_velocity(const RotorGeometry& g, const OperatingState& op, double r, double psi,
                                 const SectionMotion& motion = {}, double inflow_velocity = 0.0);

/// Rigid-blade, zero-inflow reverse-flow test: U_T < 0, i.e. x + mu_x sin psi < 0 (x < mu_x |sin psi| on
/// the retreating side).
bool in_reverse_flow(const OperatingState& op, double x, double psi);

}  // namespace rotor::flow
