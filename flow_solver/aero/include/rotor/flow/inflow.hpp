#pragma once
// Induced inflow models that need no flow solver. Inflow ratios are non-dimensional on the tip speed
// Omega R and positive DOWN through the disc (along -z of the hub frame): lambda = mu_z + lambda_i.
// Wake skew chi = atan2(mu_x, lambda): 0 in hover/axial flight, 90 deg for an edgewise rotor.
//
// (a) Blade-element momentum theory for hover / axial flight, station by station (annulus momentum
//     dC_T = 4 F lambda lambda_i x dx against the blade element), with Prandtl tip loss
//     F = (2/pi) acos(exp(-f)), f = (N_b/2)(1 - x)/(x phi), and optionally the root loss of the same form,
//     f = (N_b/2) x/((1 - x) phi) (Leishman, Principles of Helicopter Aerodynamics, ch. 3).
// (b) Glauert momentum theory in forward flight, lambda = mu_z + C_T / (2 sqrt(mu_x^2 + lambda^2)), with a
//     linear first-harmonic distribution lambda_i = lambda0 (1 + kx x cos psi + ky x sin psi) (psi = 0
//     downstream, so kx > 0 means more inflow at the rear of the disc; ky < 0 less on the advancing side).
// (c) Pitt-Peters 3-state dynamic inflow:
//        M d/dpsi [l0, l1s, l1c] + L^-1 [l0, l1s, l1c] = [C_T, C_1s, C_1c],
//        lambda_i(x, psi) = l0 + l1s x sin psi + l1c x cos psi,
//     in the "natural" pairing where each load is the projection of the disc loading on the inflow shape
//     of its state: C_1s = sum_blades int fz r sin psi dr / (rho pi R^2 (Omega R)^2 R) (thrust on the
//     advancing side), C_1c likewise with cos psi (thrust at the rear). Then
//        M = diag(128/(75 pi), 16/(45 pi), 16/(45 pi)),
//        L = Lt diag(1/V_T, 1/V_m, 1/V_m),
//        Lt = [[1/2, 0, -t], [0, 2 (1 + X^2), 0], [t, 0, 2 (1 - X^2)]],  X = tan(chi/2), t = 15 pi X / 64,
//        V_T = sqrt(mu_x^2 + lambda^2), V_m = (mu_x^2 + lambda (lambda + l0)) / V_T.
//     (This is Peters & HaQuang 1988 with the sign of the moment rows flipped so that the apparent mass is
//     positive.) The steady state with C_1s = C_1c = 0 is Glauert's momentum inflow with
//     kx = 15 pi/32 tan(chi/2), and in hover l0 = sqrt(C_T/2).
#include <Eigen/Dense>
#include <cstdint>
#include <span>
#include <vector>

#include "rotor/flow/rotor_kinematics.hpp"
#include "rotor/flow/section_aero.hpp"

namespace rotor::flow {

// ---------------------------------------------------------------- (a) hover / axial BEM
struct HoverBemOptions {
  bool tip_loss = true;
  bool root_loss = false;
  /// Small-angle blade element (U_T = Omega r, cl only, no drag in thrust): the assumptions of the
  /// closed-form BEM inflow. Off: full resolution with phi, (U_T^2 + U_P^2) and drag.
  bool small_angle = false;
  double tolerance = 1e-13;  ///< on lambda_i
  int max_iterations = 200;
};

struct BemStation {
  double x = 0.0;         ///< r/R
  double lambda = 0.0;    ///< total inflow ratio mu_z + lambda_i
  double lambda_i = 0.0;  ///< induced inflow ratio
  double phi = 0.0;       ///< inflow angle [rad]
  double alpha = 0.0;     ///< angle of attack [rad]
  double mach = 0.0;
  double tip_loss = 1.0;  ///< combined Prandtl factor F (tip x root)
  AirfoilCoefficients coefficients{};
  double dct_dx = 0.0;  ///< dC_T/dx
  double dcq_dx = 0.0;  ///< dC_Q/dx
  bool converged = false;
};

struct HoverBemResult {
  std::vector<BemStation> stations;
  double ct = 0.0, cq = 0.0, cp = 0.0;  ///< trapezoidal integrals over the given stations
  bool converged = false;               ///< every station converged
};

/// Hover or axial flight (requires op.mu_x() == 0; op.mu_z() is the climb inflow). The collective and
/// twist come from g and op (at psi = 0; cyclic is ignored), Mach numbers from the atmosphere.
/// @param x_stations r/R, strictly increasing; loads are integrated over [x_stations.front(), back()].
/// @throws std::invalid_argument on an in-plane free stream or bad stations.
HoverBemResult solve_hover_bem(const RotorGeometry& g, const OperatingState& op, const Atmosphere& air,
                               const AirfoilModel& airfoil, std::span<const double> x_stations,
                               const HoverBemOptions& options = {});

/// Prandtl tip (and root) loss factor at x for inflow angle phi > 0 [rad].
double prandtl_loss_factor(int blade_count, double x, double phi, bool tip, bool root);

// ---------------------------------------------------------------- (b) momentum and linear inflow
struct MomentumInflow {
  double lambda = 0.0;     ///< total inflow ratio
  double lambda_i = 0.0;   ///< induced part lambda - mu_z
  double wake_skew = 0.0;  ///< chi [rad]
  int iterations = 0;
  bool converged = false;
};

/// Glauert: lambda = mu_z + C_T / (2 sqrt(mu_x^2 + lambda^2)), solved by Newton's method.
MomentumInflow glauert_inflow(double ct, double mu_x, double mu_z, double tolerance = 1e-14,
                              int max_iterations = 100);

enum class LinearInflowModel : std::uint8_t {
  kColeman,     ///< kx = tan(chi/2), ky = 0 (Coleman, Feingold & Stempin 1945)
  kDrees,       ///< kx = 4/3 (1 - cos chi - 1.8 mu^2) / sin chi, ky = -2 mu (Drees 1949)
  kPittPeters,  ///< kx = 15 pi/32 tan(chi/2), ky = 0 (Pitt & Peters 1981)
  kWhiteBlake,  ///< kx = sqrt(2) sin chi, ky = 0 (White & Blake 1979)
  kPayne,       ///< kx = 4/3 (mu/lambda) / (1.2 + mu/lambda), ky = 0 (Payne 1959)
  kHowlett,     ///< kx = sin^2 chi, ky = 0 (Howlett 1981)
};

struct LinearInflowFactors {
  double kx = 0.0;
  double ky = 0.0;
};

/// First-harmonic factors at wake skew chi [rad], in-plane advance ratio mu_x and total inflow lambda.
LinearInflowFactors linear_inflow_factors(LinearInflowModel model, double wake_skew, double mu_x,
                                          double lambda);

struct LinearInflow {
  MomentumInflow momentum{};
  LinearInflowFactors factors{};
  double mu_z = 0.0;
  /// Induced inflow lambda_i(x, psi) = lambda0 (1 + kx x cos psi + ky x sin psi).
  [[nodiscard]] double induced(double x, double psi) const;
  /// Total inflow ratio mu_z + lambda_i(x, psi).
  [[nodiscard]] double total(double x, double psi) const { return mu_z + induced(x, psi); }
};

LinearInflow linear_inflow(double ct, double mu_x, double mu_z,
                           LinearInflowModel model = LinearInflowModel::kDrees);

// ---------------------------------------------------------------- (c) Pitt-Peters dynamic inflow
struct PittPetersForcing {
  double ct = 0.0;   ///< C_T
  double c1s = 0.0;  ///< sin-psi moment of the thrust (advancing side), see the file comment
  double c1c = 0.0;  ///< cos-psi moment of the thrust (rear of the disc)
};

class PittPetersInflow {
 public:
  /// States [l0, l1s, l1c] (induced, non-dimensional).
  using State = Eigen::Vector3d;

  PittPetersInflow() = default;
  explicit PittPetersInflow(const State& initial) : state_(initial) {}

  [[nodiscard]] static Eigen::Matrix3d apparent_mass();
  /// L(chi, V_T, V_m) = Lt(chi) diag(1/V_T, 1/V_m, 1/V_m).
  [[nodiscard]] static Eigen::Matrix3d gain_matrix(double wake_skew, double v_t, double v_m);
  /// Lt(chi), the velocity-free part of L.
  [[nodiscard]] static Eigen::Matrix3d gain_shape(double wake_skew);

  /// d state / d psi for the given loads and free stream.
  [[nodiscard]] State derivative(const State& s, const PittPetersForcing& f, double mu_x, double mu_z) const;
  /// One classical Runge-Kutta step of dpsi = Omega dt [rad] with the loads held over the step.
  void step(double dpsi, const PittPetersForcing& f, double mu_x, double mu_z);

  [[nodiscard]] const State& state() const { return state_; }
  void set_state(const State& s) { state_ = s; }
  [[nodiscard]] double induced(double x, double psi) const;
  /// Wake skew of the current state [rad].
  [[nodiscard]] double wake_skew(double mu_x, double mu_z) const;

 private:
  State state_ = State::Zero();
};

}  // namespace rotor::flow
