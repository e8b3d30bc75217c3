#pragma once
// Surface pressure and sectional loads from a PotentialSolver state.
//
// Cp = (p - p_inf) / (1/2 rho_inf V_ref^2) = 2 / (gamma M_ref^2) (rho^gamma - 1).
// Section axes (per station, in the section plane normal to the span axis Grid::span_axis(): the hub
// y-z plane, or for a coned grid that plane tilted by the precone): chord direction c_hat from LE to
// TE, normal n_hat = c_hat rotated toward up (+z for an unconed, unpitched section). cn along n_hat, cc
// along c_hat (aft positive, like drag). Lift/drag are normal/along the local onset flow -V_f at the
// station's point on the pitch axis, projected on the section plane: drag along it, lift perpendicular,
// positive up. cm about the axis at moment_axis_x_over_c on the chord, nose-up positive (right-handed
// about the span axis). The force vector is in hub axes (thrust along +z, the shaft), per unit span
// along the span axis; the station's r is that span (its hub-plane radius is r cos(precone)).
#include <vector>

#include "rotor/flow/potential_solver.hpp"

namespace rotor::flow {

struct LoadOptions {
  CpReference reference = CpReference::LocalSection;
  double free_stream_nd = 0.0;  ///< free-stream speed / a_inf (2-D: M_inf; rotor: mu M_tip)
  double tip_speed_nd = 0.0;    ///< Omega R / a_inf (rotor), unused in 2-D unless chosen
  double moment_axis_x_over_c = 0.25;
  // Dimensional scales for the SI force/moment fields (defaults give non-dimensional values).
  double chord = 1.0;    ///< [m]
  double a_inf = 1.0;    ///< [m/s]
  double rho_inf = 1.0;  ///< [kg/m^3]
};

struct SurfacePoint {
  int station = 0;
  double r = 0.0;         ///< span of the station [m] (the radius when unconed; 0 in 2-D)
  double x_over_c = 0.0;  ///< chordwise position from the LE
  int surface = +1;       ///< +1 upper, -1 lower
  double cp = 0.0;
  double mach = 0.0;  ///< relative Mach number
  int i = 0;          ///< grid index along the wall
};

struct SectionLoads {
  int station = 0;
  double r = 0.0;      ///< span of the station [m] (the radius when unconed)
  double m_ref = 0.0;  ///< reference Mach number used for the coefficients
  double cn = 0, cc = 0, cl = 0, cd = 0, cm = 0;
  Vec3 force{};       ///< pressure force per unit span in hub axes [N/m]
  double moment = 0;  ///< moment about the moment axis per unit span, about the span axis [N m/m]
};

std::vector<SurfacePoint> surface_distribution(const PotentialSolver& s, const LoadOptions& o);
std::vector<SectionLoads> section_loads(const PotentialSolver& s, const LoadOptions& o);
/// Reference Mach number for a station under the chosen reference.
double reference_mach(const PotentialSolver& s, const LoadOptions& o, int station);

}  // namespace rotor::flow
