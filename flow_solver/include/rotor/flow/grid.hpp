#pragma once
// Structured grids for the full-potential solver.
//
// Index convention (all grids): i = xi (chordwise, wrapping round the section for C grids),
// j = eta (away from the surface / wake cut; j = 0 on it), k = zeta (span, increasing radius).
// Storage holds one ghost row j = -1 below the surface: for wall nodes it is the mirror
// 2 x(0) - x(1); for cut nodes (wake, tip slit) it is the partner node across the cut at j = 1.
//
// C-grid chordwise ordering: i = 0 is the downstream end of the UPPER wake, i = n_wake the upper
// trailing edge, then the upper surface to the leading edge, the lower surface to the lower trailing
// edge i = ni-1-n_wake, and the lower wake to i = ni-1. The cut partner of node i is ni-1-i.
// This ordering makes (xi, eta, zeta = +x) right-handed, so 1/J > 0.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "rotor/flow/types.hpp"

namespace rotor::flow {

/// Parametric section surface in chord coordinates (X from the leading edge 0 to the trailing
/// edge 1, Z up), t in [0, 1]: t = 0 upper trailing edge, t = 0.5 leading edge, t = 1 lower
/// trailing edge. The trailing edge must be closed (sharp or cusped).
using SectionShape = std::function<std::pair<double, double>(double t)>;

/// NACA 4-digit section ("0012", "2412", ...). Cosine clustering at LE and TE is built into t.
/// closed_te uses the -0.1036 x^4 coefficient so the trailing edge is sharp.
/// @throws std::invalid_argument for a malformed designation.
SectionShape naca4(const std::string& designation, bool closed_te = true);

/// Symmetric Joukowski airfoil scaled to unit chord, LE at X = 0 (cusped trailing edge).
/// zeta = z + b^2/z, circle centre (-m, 0), radius a = b + m, b = 1 before scaling;
/// thickness ~ (3 sqrt3 / 4) m.
struct Joukowski {
  double m = 0.1;  ///< thickness parameter (circle offset along the real axis), b = 1
  SectionShape shape() const;
  double chord() const;  ///< chord before scaling (b = 1)
  /// Exact incompressible lift coefficient at angle of attack alpha [rad] (Kutta condition at the cusp).
  double exact_cl(double alpha) const;
  /// Exact incompressible surface Cp at the section parameter t (same t as shape()).
  double exact_cp(double t, double alpha) const;
};

enum class JminType : std::uint8_t { Wall, Cut, Fixed };

struct Grid {
  int ni = 0, nj = 0, nk = 0;
  bool two_d = true;              ///< one chordwise plane; zeta terms dropped, unit span along +x
  int n_wake = 0;                 ///< wake nodes per side of a C grid (0 for non-C grids)
  int k_root = 0;                 ///< first blade station (3-D), 0 in 2-D
  int k_tip = 0;                  ///< last blade station (3-D), 0 in 2-D
  std::vector<Vec3> x;            ///< node coordinates (nd), ghost row included
  std::vector<Vec3> x_ref;        ///< undeformed coordinates (for shearing)
  std::vector<Vec3> xdot;         ///< grid velocity relative to the blade frame (nd)
  std::vector<double> decay;      ///< shearing decay f in [0,1] per node (1 on the surface)
  std::vector<JminType> jmin;     ///< per (i,k): type of the j = 0 node
  std::vector<int> partner;       ///< per i: cut partner index (ni-1-i) or -1
  std::vector<double> station_r;  ///< per k: span of the station along span_axis() (nd), 0 in 2-D
  double pitch_axis = 0.25;       ///< x/c of the pitch axis (y = 0 in the hub frame)
  /// Precone beta_p [rad] (cone_blade_grid): the undeformed pitch axis runs from the hub centre along
  /// span_axis(), tip up for beta_p > 0; 0 for the generators' grids (pitch axis along +x).
  double precone = 0.0;

  /// Unit vector of the undeformed pitch axis: (cos beta_p, 0, sin beta_p). Station k's section lies in
  /// the plane through station_r[k] span_axis() normal to it, so its hub-plane radius is r cos beta_p.
  Vec3 span_axis() const { return {std::cos(precone), 0.0, std::sin(precone)}; }

  std::size_t idx(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * (nj + 1) + static_cast<std::size_t>(j + 1)) * ni + i;
  }
  std::size_t sidx(int i, int k) const { return static_cast<std::size_t>(k) * ni + i; }
  std::size_t size() const { return static_cast<std::size_t>(ni) * (nj + 1) * nk; }
  int i_te_upper() const { return n_wake; }
  int i_te_lower() const { return ni - 1 - n_wake; }
  bool is_blade_station(int k) const { return two_d || (k >= k_root && k <= k_tip); }
  /// Rebuild the ghost-row coordinates (mirror at walls, partner at cuts).
  void update_ghost_coordinates();
  /// Minimum of 1/J over all real nodes (central-difference node Jacobian); > 0 for a valid grid.
  double min_jacobian_volume() const;
};

/// Sizes and stretching of a C grid in one chordwise plane.
struct CGridSpec {
  int ni = 161;                  ///< total nodes in xi, including both wake branches
  int nj = 41;                   ///< nodes in eta
  int n_wake = 24;               ///< wake nodes per side; surface nodes = ni - 2 n_wake (odd)
  double far_field = 15.0;       ///< outer boundary radius and wake length [chords]
  double wall_spacing = 0.004;   ///< first cell height at the surface [chords]
  int smoothing_iterations = 0;  ///< optional elliptic (Winslow) smoothing sweeps of the outer part
  double smoothing_weight = 0.5;
};

/// Single-plane (2-D) C grid around a section. Surface nodes are Wall, wake nodes Cut.
/// The section lies in the hub y-z plane: y = pitch_axis - X (LE toward +y), z = Z, then pitched by
/// `pitch` [rad, nose up] about the pitch axis.
Grid make_airfoil_grid(const SectionShape& shape, const CGridSpec& spec, double pitch = 0.0,
                       double pitch_axis = 0.25);

/// Spanwise layout of a C-H blade grid (lengths in chords).
struct BladeGridSpec {
  CGridSpec section;         ///< chordwise plane sizes (ni, nj, n_wake, far field, wall spacing)
  int nk = 32;               ///< total stations: root plane .. tip .. outer radial boundary
  int nk_blade = 22;         ///< stations on the blade, root to tip inclusive
  double r_root = 1.2;       ///< root plane radius [chords]
  double r_tip = 6.0;        ///< tip radius [chords]
  double r_outer = 9.0;      ///< outer radial boundary [chords]
  double tip_spacing = 0.1;  ///< spanwise spacing at the tip [chords]
  /// Geometric twist theta(r) [rad, nose up], applied about the pitch axis (collective included).
  std::function<double(double r)> twist = [](double) { return 0.0; };
};

/// 3-D C-H grid: C grids in planes x = r, H across the span. Beyond the tip the section collapses to
/// a slit (Cut nodes with zero jump) so the tip is closed. PotentialSolver accepts it (the slit's
/// leading-edge fold node is interpolated, root plane dPhi/dr = 0, outer radial plane far field). The
/// slit planes use the full-thickness section's normals for their j lines, so they match the blade
/// planes away from the surface and the cells ahead of the slit leading edge are not folded.
Grid make_blade_grid(const SectionShape& shape, const BladeGridSpec& spec, double pitch_axis = 0.25);

/// v turned about the hub's chordwise axis (+y through the hub centre) by the precone angle, tip up:
/// (x cos b - z sin b, y, x sin b + z cos b), so the point s along +x goes to s (cos b, 0, sin b).
Vec3 coned(const Vec3& v, double precone);

/// Cones a blade grid: every node (x, x_ref, xdot) turned rigidly by coned(), Grid::precone set (angles
/// add). The whole grid turns, so the root plane (dPhi/dr = 0) and the outer radial plane stay grid
/// planes, and the solver's frame velocity Omega z x r is that of the coned blade (the tip moves at
/// Omega R cos beta_p). @throws std::invalid_argument for a 2-D grid or a non-finite angle.
void cone_blade_grid(Grid& g, double precone);

/// Curvilinear verification grid: annulus sector r in [r0, r1], theta in [t0, t1] in the y-z plane
/// (i along theta, j along r) with a smooth interior perturbation of amplitude `wiggle` (fraction of
/// the local spacing). All boundaries are Fixed (Dirichlet).
Grid make_sector_grid(int ni, int nj, double r0, double r1, double t0, double t1, double wiggle);

/// Winslow smoothing of interior nodes j >= j_start of every plane (boundaries held). Used by the
/// generators when CGridSpec::smoothing_iterations > 0.
void smooth_winslow(Grid& g, int iterations, double weight, int j_start);

}  // namespace rotor::flow
