#pragma once
// Prescribed helical hover wake and the partial inflow it gives a planar-wake CFD blade
// (flow-methods.md 1.9, "hover variants").
//
// Units: lengths on the rotor radius R, circulation on Omega R^2, velocities on the tip speed Omega R.
// Axes: the hub frame with blade 0 at azimuth 0 along +x, rotation about +z (thrust +z), so at that
// instant the blade frame of the CFD (x radial, y toward the leading edge, z up) coincides with it.
//
// Geometry: Landgrebe's generalized hover wake (A. J. Landgrebe, "The wake geometry of a hovering
// helicopter rotor and its influence on rotor performance", JAHS 17(4), 1972; the form of Leishman,
// Principles of Helicopter Aerodynamics, ch. 10). Tip vortex at wake age psi_w [rad]:
//   r/R = A + (1 - A) exp(-Lambda psi_w),          A = 0.78, Lambda = 0.145 + 27 C_T,
//   z/R = k1 psi_w                   (psi_w <= 2 pi / N_b),
//       = k1 2 pi / N_b + k2 (psi_w - 2 pi / N_b)  (after the first blade passage),
//   k1 = -0.25 (C_T / sigma + 0.001 theta_tw),     k2 = -(1.41 + 0.0141 theta_tw) sqrt(C_T / 2),
// theta_tw the linear twist in degrees (negative: nose down at the tip). A tabulated trajectory (a
// measured one, e.g. TM-81232 Fig. 10 for the Caradonna-Tung rotor) can replace r/R, z/R or both. The same
// constants appear in cibinjoseph/prescribed_wake (landgrebe.m and its slides; the slides print the twist
// term of k2 as 0.001 theta_tw, which does not matter for the untwisted blades of the Caradonna-Tung rotor).
//
// Inboard vortex sheet: Landgrebe's wake also prescribes the trailed sheet inboard of the tip vortex,
// a straight line in (r, z) that descends much faster than the tip vortex does before its first blade
// passage: z/R = psi_w (K_root + (K_tip - K_root) r/R), K_root = -2.2 sqrt(C_T / 2) at its root end and
// K_tip = -2.7 sqrt(C_T / 2) at its tip end (constants as quoted from Landgrebe 1972 in the secondary
// literature; the paper itself was not at hand, so the case file can replace both).
//
// Vorticity: each blade trails filaments, filament j released at x_j carrying
// Gamma(inboard of x_j) - Gamma(outboard of x_j), radial position scaled by its release radius,
// r_j(psi_w) = x_j r_tip(psi_w) (the rolled-up tip vortex, x_j = 1, carries the peak bound circulation and
// follows the tip trajectory; the inboard filaments discretise the trailed sheet dGamma/dr inboard of the
// peak and descend as the sheet, z = sheet_z(x_j, psi_w)). Bound vortices are not
// included: the CFD resolves blade 0's own, and for two blades the other one lies on blade 0's line.
// Each filament is a chain of straight segments with a Vatistas (n = 2) core:
//   v = v_line h^2 / sqrt(r_c^4 + h^4),   h the distance to the segment's line.
#include <Eigen/Dense>
#include <span>
#include <vector>

namespace rotor::flow {

/// Biot-Savart velocity at p of the straight vortex segment a -> b of circulation gamma (right-handed
/// about a -> b), desingularised with a Vatistas n = 2 core of radius core_radius (0: the line vortex).
Eigen::Vector3d segment_velocity(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p,
                                 double gamma, double core_radius);

/// A curve of the tip vortex tabulated against its wake age, piecewise linear (e.g. a measured
/// trajectory, or another code's free wake). Ages [rad] from 0, strictly increasing.
struct WakeCurve {
  std::vector<double> age, value;
  bool empty() const { return age.empty(); }
  /// Value at age psi_w; beyond the last age the last value (hold) or the last interval's slope
  /// continued (extend).
  double at(double psi_w, bool extend) const;
};

/// Tip-vortex trajectory of a hovering rotor: r/R = A + (1 - A) exp(-Lambda psi_w), z/R piecewise
/// linear in the wake age with slope k1 before the first blade passage (age 2 pi / N_b) and k2 after;
/// or, where given, the tabulated radius_table (held beyond its last age: the contracted far wake) and
/// z_table (its last slope continued: the far wake's steady descent).
struct HoverWakeGeometry {
  double A = 0.78, Lambda = 0.0, k1 = 0.0, k2 = 0.0;
  WakeCurve radius_table, z_table;
  /// Inboard vortex sheet: descent rates (z/R per radian of age) of its root end (r/R = 0) and of its tip
  /// end (r/R = 1), linear in between and constant from age 0 on.
  double sheet_k_root = 0.0, sheet_k_tip = 0.0;
  int blades = 2;
  double radius(double psi_w) const;  ///< r/R of the tip vortex
  double z(double psi_w) const;       ///< z/R of the tip vortex (negative: below the rotor plane)
  /// z/R of the inboard sheet at age psi_w where it was released at x_release = r/R.
  double sheet_z(double x_release, double psi_w) const;
  /// Where the tip trajectory comes from: "Landgrebe", "tabulated" (r and z) or the one table given
  /// ("tabulated radius", "tabulated height") with the fit for the other.
  const char* trajectory_source() const;
};

/// Landgrebe's generalized wake (see the file comment) at thrust ct, solidity sigma, linear twist
/// twist_deg [deg] and N_b blades. @throws std::invalid_argument unless ct > 0, sigma > 0, blades >= 1.
HoverWakeGeometry landgrebe_wake(double ct, double sigma, int blades, double twist_deg);

/// One trailed filament of each blade.
struct WakeFilament {
  double x_release = 1.0;    ///< release radius r/R on the blade
  double gamma = 0.0;        ///< Gamma inboard - Gamma outboard of x_release, on Omega R^2
  double core_radius = 0.0;  ///< Vatistas core radius / R
  /// Age [rad] below which blade 0's own filament is left out of the partial inflow: the part that the
  /// CFD's planar wake cut already represents.
  double near_age = 0.0;
  /// Part of the inboard sheet (descends at HoverWakeGeometry::sheet_z), not the tip vortex.
  bool sheet = false;
};

struct WakeDiscretisation {
  double turns = 20.0;  ///< wake length in revolutions of age (the far wake beyond is truncated)
  double dpsi = 2.5 * 3.14159265358979323846 / 180.0;  ///< age step of the straight segments [rad]
};

/// A hover wake of N_b identical blades: blade b at azimuth 2 pi b / N_b, all trailing the filaments.
class PrescribedWake {
 public:
  PrescribedWake(const HoverWakeGeometry& geometry, std::vector<WakeFilament> filaments,
                 const WakeDiscretisation& d = {});
  /// Velocity at p induced by the whole wake (every blade, every age).
  Eigen::Vector3d total(const Eigen::Vector3d& p) const;
  /// The part of total(p) that the CFD of blade 0 already represents: blade 0's filaments younger
  /// than their near_age.
  Eigen::Vector3d near(const Eigen::Vector3d& p) const;
  /// total - near, the partial inflow's velocity (computed directly, not as a difference).
  Eigen::Vector3d partial(const Eigen::Vector3d& p) const;
  const HoverWakeGeometry& geometry() const { return geo_; }
  const std::vector<WakeFilament>& filaments() const { return filaments_; }

 private:
  /// Position of filament f of blade b at age psi_w.
  Eigen::Vector3d point(const WakeFilament& f, int b, double psi_w) const;
  /// Velocity at p of filament f of blade b over the ages [from, to].
  Eigen::Vector3d filament_velocity(const WakeFilament& f, int b, double from, double to,
                                    const Eigen::Vector3d& p) const;

  HoverWakeGeometry geo_;
  std::vector<WakeFilament> filaments_;
  WakeDiscretisation d_;
};

/// Options of wake_filaments.
struct TrailerOptions {
  int inboard_trailers = 8;      ///< filaments that discretise the sheet inboard of the peak
  double tip_core_radius = 0.0;  ///< Vatistas core of the tip vortex / R
  double cut_length = 0.0;       ///< CFD planar wake cut behind the quarter chord / R
  bool sheet_descent = true;     ///< inboard filaments descend as the sheet (else with the tip vortex)
};

/// Filaments of a blade with bound circulation gamma(x) tabulated at x (increasing, on Omega R^2):
/// the tip vortex (x = 1, strength the peak bound circulation) and inboard_trailers filaments from the
/// root to the peak carrying the circulation drops between them, the innermost one the root vortex.
/// The inboard filaments' cores are half their spacing, so that they act as a smoothed sheet rather
/// than line vortices passing the next blade. near_age = cut_length / x_release: the age at which the
/// trailed vorticity, moving at Omega r along the cut, leaves the CFD grid.
std::vector<WakeFilament> wake_filaments(std::span<const double> x, std::span<const double> gamma,
                                         const TrailerOptions& o);

}  // namespace rotor::flow
