#pragma once
// Internal: the per-row loops of the residual (node gradient and density, face fluxes), of the metrics
// (node and face) and of the grid motion as plain loops over arrays in their own translation unit,
// cloned for AVX-512 and AVX2 machines (row_kernels.cpp).
#include <cstddef>

#include "rotor/flow/types.hpp"

namespace rotor::flow::detail {

/// Pointers to the first node of a row (nd, blade frame; see PotentialSolver).
struct DensityRow {
  const double *d0, *d1, *d2;  ///< node differences of Phi along xi, eta, zeta
  const Vec3 *s0, *s1, *s2;    ///< node area vectors
  const double* vol;           ///< geometric node volume
  const Vec3 *vf, *xdot;       ///< frame velocity and grid velocity
  const double *phi, *phi_n, *phi_nm1;
  Vec3* grad;
  double *a2, *rho, *m2;    ///< Bernoulli bracket (a^2), density, squared Mach number relative to the grid
  double *uc0, *uc1, *uc2;  ///< contravariant velocities relative to the grid
};

struct DensityParams {
  int time_levels = 0;  ///< 0 steady, 2 backward Euler, 3 BDF2
  double dt = 1.0;
  bool span = true;  ///< 3-D: the zeta contravariant velocity (0 in 2-D)
  double gm1 = 0.4;
  double arg_floor = 1e-3;
  /// Also M^2 and the contravariant velocities (the inputs of the switch, the fluxes and the sweeps);
  /// false: the gradient, a^2 and density of the state only (what a finished time step needs).
  bool residual_inputs = true;
  /// Every grid velocity of the rows is zero (a grid at rest): the loop does not read them.
  bool grid_at_rest = false;
};

/// grad = (d0 s0 + d1 s1 + d2 s2) / vol over the row, then what density_from_gradients computes.
void density_row(const DensityRow& r, std::size_t count, const DensityParams& p);
/// From r.grad: a^2 = 1 - (gamma - 1)(Phi_t - xdot.grad + q^2/2 - V_f^2/2) (floored), rho = a^5 (gamma
/// 1.4), and with p.residual_inputs M^2 and the contravariant velocities of q - xdot, q = grad - V_f.
void density_from_gradients(const DensityRow& r, std::size_t count, const DensityParams& p);

/// Pointers to the first node n0 of a row; the faces are those between node n and n + s (s the
/// stride of direction D), stored at n.
struct FluxRow {
  const double *phi, *rho, *nu;  ///< potential, density, switch
  const double *d0, *d1, *d2;    ///< node differences of Phi
  const double *a0, *a1, *a2;    ///< face flux coefficients S_D . S_m / vol
  const double* w;               ///< face volume flux of V_f + xdot
  double *rt, *fl;               ///< out: biased face density, mass flux
  std::ptrdiff_t s;              ///< stride of D
};

/// Face density and mass flux of the D-faces of nodes [begin, end) of the row. bias: Holst-Ballhaus
/// upwinding of the density along D; lo / hi: the upwind neighbour behind node n (n - s) / ahead of
/// n + s (n + 2 s) exists for every face of the span.
void flux_span(int D, const FluxRow& r, int begin, int end, bool bias, bool lo, bool hi);

/// Pointers to the node n0 of a row for the face metrics of direction D (faces between n and n + se).
struct FaceMetricsRow {
  const Vec3* x;                ///< node positions
  const Vec3 *dx0, *dx1, *dx2;  ///< node tangents (differences of x along xi, eta, zeta)
  const Vec3* cc;               ///< cell centres (3-D; the cell (i, j, k) spans i..i+1 etc.)
  Vec3* area;                   ///< out: face area vector
  double *a0, *a1, *a2;         ///< out: flux coefficients S_D . S_m / vol
  std::ptrdiff_t se;            ///< stride of D
  std::ptrdiff_t s1, s2;        ///< strides of D + 1 and D + 2 (mod 3): the dual face's diagonals
};

/// Face metrics of the faces of nodes [begin, end): tangents t_m (t_D the difference across the face,
/// the others face means), S_m = t_(m+1) x t_(m+2), vol = t_0 . S_0, and the area vector that closes
/// the node cells: with dual, half the cross product of the diagonals through the four cell centres
/// around the edge (which must exist for every face of the span), else S_D.
void face_metrics_span(int D, const FaceMetricsRow& r, int begin, int end, bool dual);

/// One row of reference nodes moved by the grid motion (grid_motion.hpp): the rotations of node i are
/// given by turn_terms of its weighted angles, in the order of the kinematics: pitch R_x, lag slope
/// R_z(v'), flap slope R_y(-w'), flap R_y(-beta), lag R_z(zeta).
struct MovedRow {
  const Vec3* x_ref;     ///< reference positions
  const double* f;       ///< shearing weights
  const double* s[5];    ///< sines of the five rotations
  const double* cm1[5];  ///< cosines - 1
  Vec3* x;               ///< out: moved positions
};

struct MovedParams {
  double r = 0.0, hinge_r = 0.0;  ///< station radius, hinge radius [chords]
  Vec3 trans{};                   ///< elastic translation (u, v, w) of the station [chords]
};

/// X = p + f trans + (R_s R_x - I) q + (R_h - I) arm with q = p - (r, 0, 0) and arm the position
/// relative to the hinge (grid_motion.cpp), built from the R - I parts so zero motion returns p.
void moved_row(const MovedRow& r, std::size_t count, const MovedParams& p);

/// A three-point difference along a grid line, ((c0 f(n) + c1 f(n + o1)) + c2 f(n + o2)) / 2: central
/// inside, second-order one-sided at the ends (potential_solver.cpp's line_diff).
struct LineStencil {
  double c0, c1, c2;
  std::ptrdiff_t o1, o2;
};

/// Pointers to the node n0 of a row for the node metrics.
struct NodeMetricsRow {
  const Vec3* x;          ///< node positions
  Vec3 *dx0, *dx1, *dx2;  ///< out: node tangents along xi, eta, zeta
  Vec3 *s0, *s1, *s2;     ///< out: node area vectors t1 x t2, t2 x t0, t0 x t1
  double* vol;            ///< out: t0 . s0
  LineStencil l1, l2;     ///< the eta and zeta differences of the row
};

/// Node metrics of nodes [begin, end) of the row, xi differences central (0 < begin, end < ni).
void node_metrics_span(const NodeMetricsRow& r, int begin, int end);

}  // namespace rotor::flow::detail
