#pragma once
// Moment trim of a rotor in forward flight: the collective theta0 and the cyclic theta1c, theta1s
// (OperatingState) are changed once per revolution until the rotor thrust and the first harmonics of
// the blade's root flap moment reach their targets (zero for a hingeless or wind-tunnel rotor trimmed to
// zero hub moments). Each update is a relaxed Newton step on the revolution's measured loads with the
// sensitivity of a quasi-steady blade-element rotor (rigid blade, uniform inflow); the CFD's own
// sensitivity differs from it (3-D tip relief, the planar wake), which makes the iteration linear rather
// than quadratic but leaves its fixed point alone.
//
// Measured per revolution of one blade (hub rotating frame, DESIGN.md section 3; azimuth psi = 0 with
// the blade downstream, 90 deg advancing):
//   thrust        T = N_b x the mean over psi of the blade thrust [N]
//   flap_1c/1s    first harmonics of the blade's flap moment about the hub, M(psi) = int r fz dr
//                 ~ M_0 + M_1c cos psi + M_1s sin psi [N m]: M_1s > 0 lifts more on the advancing side,
//                 M_1c > 0 at the rear. With three or more blades they are the hub's roll and pitch
//                 moments (times N_b / 2); zero M_1c and M_1s is zero hub moment.
#include <array>
#include <optional>
#include <span>

#include "rotor/flow/rotor_kinematics.hpp"
#include "rotor/flow/section_aero.hpp"

namespace rotor::flow {

struct TrimControls {
  double theta0 = 0.0;   ///< collective [rad]
  double theta1c = 0.0;  ///< lateral cyclic [rad], theta0 + theta1c cos psi + theta1s sin psi
  double theta1s = 0.0;  ///< longitudinal cyclic [rad]
};

struct TrimLoads {
  double thrust = 0.0;   ///< rotor thrust [N]
  double flap_1c = 0.0;  ///< blade root flap moment, cos psi harmonic [N m]
  double flap_1s = 0.0;  ///< sin psi harmonic [N m]
};

/// d(T, M_1c, M_1s) / d(theta0, theta1c, theta1s), row by row [N/rad, N m/rad].
using TrimJacobian = std::array<std::array<double, 3>, 3>;

/// T and the flap-moment harmonics of samples over one revolution at equally spaced azimuths psi [rad]
/// (one blade's thrust [N] and flap moment [N m] at each), for a rotor of `blades` blades.
/// @throws std::invalid_argument on sizes that differ or fewer than 3 samples.
TrimLoads revolution_trim_loads(std::span<const double> psi, std::span<const double> blade_thrust,
                                std::span<const double> flap_moment, int blades);

/// The blade flapping as a rigid body about a hinge (or the equivalent hinge of a hingeless blade):
/// I_beta (delta'' + nu^2 delta) = M_hinge(psi) / Omega^2 - I_beta beta_p, with delta the flap angle
/// from the coned axis, ' = d/dpsi, and M_hinge the aerodynamic flap moment about the hinge. Its
/// steady periodic first harmonics are what turn a cyclic's hub moment away from the rigid blade's: a
/// soft blade (nu near 1) answers a cyclic mostly by tilting its tip path, with a hub moment
/// (nu^2 - 1) I_beta Omega^2 delta_1 in place of the stiff blade's aerodynamic one.
struct FlapHinge {
  double radius = 0.0;     ///< e [m], hinge radius (a hingeless blade's clamp)
  double frequency = 1.0;  ///< nu: the rotating first flap frequency / Omega [-], >= 1 for a positive spring
  double inertia = 0.0;    ///< I_beta [kg m^2], flap inertia about the hinge, > 0
};

/// A blade-element rotor (geometry g, airfoil, air; speed and flight condition of op) at controls c,
/// with uniform induced inflow lambda_i on Omega R (+ down through the disc): its revolution loads from
/// `azimuths` equally spaced azimuths, the blade integrated over x_stations (r/R, increasing). The
/// blade is rigid, or flaps about `flap` to its steady periodic first-harmonic response (mean and
/// first harmonics of the flap equation balanced; the higher harmonics of the response left out;
/// stations inboard of the hinge stay put).
/// @throws std::invalid_argument on a flap hinge with no inertia, a frequency below 0.5 or a negative
/// radius; std::runtime_error when the flapping does not converge.
TrimLoads blade_element_trim_loads(const RotorGeometry& g, OperatingState op, const Atmosphere& air,
                                   const AirfoilModel& airfoil, std::span<const double> x_stations,
                                   double lambda_i, const TrimControls& c, int azimuths = 72,
                                   const std::optional<FlapHinge>& flap = std::nullopt);

/// The sensitivity of that rotor about controls c: central differences of half-width 0.25 deg.
TrimJacobian blade_element_trim_jacobian(const RotorGeometry& g, const OperatingState& op,
                                         const Atmosphere& air, const AirfoilModel& airfoil,
                                         std::span<const double> x_stations, double lambda_i,
                                         const TrimControls& c, int azimuths = 72,
                                         const std::optional<FlapHinge>& flap = std::nullopt);

struct TrimSettings {
  TrimLoads target;
  double thrust_tolerance = 1.0;  ///< |T - target| [N] within which the thrust is trimmed
  double moment_tolerance = 1.0;  ///< |M_1c - target|, |M_1s - target| [N m]
  double relaxation = 1.0;        ///< fraction of the Newton step taken
  double max_change = 0.0349;     ///< largest change of any control per update [rad] (2 deg)
  /// Measure the sensitivity first: the first three updates step one control each by measure_step from
  /// the start, and the Newton steps then use their finite differences (the model's sensitivity stays
  /// when they come out singular). For coupled elastic blades, whose flapping turns the flap moment's
  /// response to the cyclic away from the rigid blade's.
  bool measure_sensitivity = false;
  double measure_step = 0.0175;  ///< [rad] (1 deg)
  /// Correct the sensitivity after each Newton step by the loads' response to it (Broyden's rank-one
  /// update): the model's sensitivity is the blade-element rotor's, not the CFD's or the elastic blade's,
  /// and a measured one goes stale along the trim. Only steps whose predicted change of some load is at
  /// least secant_signal tolerances teach it: the loads a revolution judges carry noise of the order of
  /// a tolerance (the settling test's share of it and an elastic blade's ringing).
  bool secant_update = false;
  double secant_signal = 20.0;
};

/// The trim iteration: one update per revolution's loads.
class TrimController {
 public:
  /// @throws std::invalid_argument when j is singular (no control moves one of the loads).
  TrimController(const TrimSettings& s, const TrimJacobian& j, const TrimControls& start);
  /// Loads measured at the present controls. True when they are within the tolerances (the controls
  /// stay); otherwise the controls take the relaxed Newton step, scaled down as a whole so that no
  /// control changes by more than max_change.
  bool update(const TrimLoads& measured);
  [[nodiscard]] const TrimControls& controls() const { return c_; }
  [[nodiscard]] bool converged() const { return converged_; }
  [[nodiscard]] int updates() const { return updates_; }
  /// Sensitivity columns measured so far (measure_sensitivity; 3 once measured).
  [[nodiscard]] int measured_columns() const { return measured_; }
  /// The last measured loads minus the target.
  [[nodiscard]] const TrimLoads& error() const { return error_; }
  /// The sensitivity the Newton steps use (the measured one once the first three updates are done).
  [[nodiscard]] const TrimJacobian& sensitivity() const { return j_; }

  /// Everything an update depends on besides the settings: a restarted run's controller goes on from
  /// it exactly as the uninterrupted one.
  struct State {
    TrimJacobian sensitivity{};
    TrimControls controls, start;
    TrimLoads error, base;  ///< last error; the loads at the start (measure_sensitivity)
    int measured = 0;       ///< sensitivity columns measured so far
    bool converged = false;
    int updates = 0;
    TrimControls step;     ///< the last Newton step (secant_update)
    TrimLoads before;      ///< the loads it was taken from
    bool stepped = false;  ///< the last update was a Newton step
  };
  [[nodiscard]] State state() const;
  /// On a controller made with the run's settings and model sensitivity.
  /// @throws std::invalid_argument when s's model sensitivity is singular or its counts are out of
  /// range (not a state of this trim).
  void restore(const State& s);

 private:
  bool measuring(const TrimLoads& measured);
  void learn(const TrimLoads& measured);
  TrimSettings s_;
  TrimJacobian j_;
  std::array<std::array<double, 3>, 3> inverse_{};
  TrimControls c_, start_;
  TrimLoads error_, base_;
  int measured_ = 0;  // sensitivity columns measured so far (measure_sensitivity)
  bool converged_ = false;
  int updates_ = 0;
  TrimControls step_;  // the last Newton step and the loads it started from (secant_update)
  TrimLoads before_;
  bool stepped_ = false;
};

}  // namespace rotor::flow
