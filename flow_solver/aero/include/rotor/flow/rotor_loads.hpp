#pragma once
// Integration of sectional loads over the span and the blades.
//
// Input per blade: the hub-frame loads per unit span (fy, fz [N/m]) at arbitrary radial stations r [m]
// (strictly increasing), integrated by the trapezoidal rule over [r.front(), r.back()] (include the root
// and tip stations you want; no extrapolation). Per blade:
//   thrust  T_b = int fz dr                      [N]    (+z)
//   torque  Q_b = -int r fy dr                   [N m]  (the aerodynamic torque the shaft must supply;
//                                                        drag, fy < 0, gives Q_b > 0)
//   flap moment about the hub  int r fz dr       [N m]
// Rotor: sums over the blades at their azimuths psi_b; power P = Omega Q.
// Coefficients: C_T = T / (rho pi R^2 (Omega R)^2), C_Q = Q / (rho pi R^2 (Omega R)^2 R),
// C_P = P / (rho pi R^2 (Omega R)^3) = C_Q, and the first-harmonic thrust moments used by the Pitt-Peters
// forcing, C_1s = sum_b sin psi_b int r fz dr / (rho pi R^2 (Omega R)^2 R) (thrust on the advancing side,
// psi = 90 deg) and C_1c with cos psi_b (thrust at the rear, psi = 0).
#include <functional>
#include <span>
#include <vector>

#include "rotor/flow/inflow.hpp"

namespace rotor::flow {

/// Trapezoidal integral of y(x) on strictly increasing, arbitrary x.
double integrate_trapezoid(std::span<const double> x, std::span<const double> y);

struct BladeLoadIntegrals {
  double thrust = 0.0;       ///< [N]
  double torque = 0.0;       ///< [N m]
  double flap_moment = 0.0;  ///< [N m]
};

/// @throws std::invalid_argument on mismatched sizes or non-increasing stations.
BladeLoadIntegrals integrate_blade(std::span<const double> r, std::span<const double> fy,
                                   std::span<const double> fz);

struct RotorLoads {
  double thrust = 0.0, torque = 0.0, power = 0.0;  ///< [N], [N m], [W]
  double ct = 0.0, cq = 0.0, cp = 0.0;
  double c1s = 0.0, c1c = 0.0;  ///< first-harmonic thrust moments (see the file comment)

  [[nodiscard]] PittPetersForcing forcing() const { return {ct, c1s, c1c}; }
};

/// Sum of the blades at azimuths psi [rad] (one entry per blade, same order as blades).
RotorLoads rotor_loads(std::span<const BladeLoadIntegrals> blades, std::span<const double> psi, double omega,
                       double radius, double density);

/// Rotor coefficients from dimensional totals.
RotorLoads rotor_loads_from_totals(double thrust, double torque, double omega, double radius, double density);

/// Convenience: loads of a whole rotor of identical blades, evaluated from blade_element_loads at the
/// given stations and blade azimuths psi_b = psi + 2 pi b / N_b, with the induced inflow supplied as
/// lambda_i(x, psi) (positive down) and the blades rigid (only precone).
RotorLoads blade_element_rotor_loads(const RotorGeometry& g, const OperatingState& op, const Atmosphere& air,
                                     const AirfoilModel& airfoil, std::span<const double> x_stations,
                                     double psi, const std::function<double(double x, double psi)>& lambda_i);

}  // namespace rotor::flow
