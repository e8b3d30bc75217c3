#include "rotor/flow/potential_solver.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "rotor/flow/anderson.hpp"
#include "row_kernels.hpp"
#include "switch_kernel.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace rotor::flow {
namespace {

constexpr double kGm1 = kGamma - 1.0;

// Adds the scope's wall time to a PhaseTimes field.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& acc) : acc_(acc), t0_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { acc_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& acc_;
  std::chrono::steady_clock::time_point t0_;
};
constexpr double kArgFloor = 1e-3;  // floor of the Bernoulli bracket (vacuum guard)

// Node difference along d: central inside, second-order one-sided at the ends of a line (a
// first-order end difference made the boundary-node density O(h) and the density error next to
// Dirichlet boundaries converge at only ~1.5 in the max norm).
// The same on a line through node n with stride s, where the node has index c in [lo, hi].
template <class T>
T line_diff(const T* f, std::size_t n, std::size_t s, int c, int lo, int hi) {
  if (c > lo && c < hi) return (f[n + s] - f[n - s]) * 0.5;
  if (hi - lo + 1 < 3) return c == lo ? f[n + s] - f[n] : f[n] - f[n - s];
  if (c == lo) return (f[n] * -3.0 + f[n + s] * 4.0 - f[n + 2 * s]) * 0.5;
  return (f[n] * 3.0 - f[n - s] * 4.0 + f[n - 2 * s]) * 0.5;
}

template <class V>
typename V::value_type diff(const V& f, const Grid& g, int i, int j, int k, int d) {
  const int lo[3] = {0, -1, 0}, hi[3] = {g.ni - 1, g.nj - 1, g.nk - 1};
  const int c[3] = {i, j, k};
  const std::size_t stride[3] = {1, static_cast<std::size_t>(g.ni),
                                 static_cast<std::size_t>(g.ni) * (g.nj + 1)};
  return line_diff(f.data(), g.idx(i, j, k), stride[d], c[d], lo[d], hi[d]);
}

// to = from, split over the threads (a serial copy of a per-node array was a visible part of a
// two-thread step)
void copy_parallel(const NodeArray& from, NodeArray& to) {
  to.resize(from.size());
  const double* src = from.data();
  double* dst = to.data();
#pragma omp parallel for schedule(static)
  for (std::size_t n = 0; n < from.size(); ++n) dst[n] = src[n];
}

// Row of the factor from the face coefficients to index - 1 (cm) and + 1 (cp) and the upwinded
// convection U; a wall row reflects its upper face (the ghost mirrors the node above).
inline void factor_coefficients(double cm, double cp, bool wall, double U, double& a, double& b, double& c) {
  if (wall) {
    cp *= 2.0;
    cm = 0.0;
  }
  a = -cm;
  b = 1.0 + cm + cp;
  c = -cp;
  if (U > 0) {
    a -= U;
    b += U;
  } else {
    c += U;
    b -= U;
  }
}

// Thomas algorithm, in place on r. a: sub, b: diag, c: super.
void thomas(std::vector<double>& a, std::vector<double>& b, std::vector<double>& c, std::vector<double>& r,
            int n) {
  for (int m = 1; m < n; ++m) {
    const double w = a[m] / b[m - 1];
    b[m] -= w * c[m - 1];
    r[m] -= w * r[m - 1];
  }
  r[n - 1] /= b[n - 1];
  for (int m = n - 2; m >= 0; --m) r[m] = (r[m] - c[m] * r[m + 1]) / b[m];
}

double wrap_pi(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

}  // namespace

PotentialSolver::PotentialSolver(Grid grid, FrameMotion frame, SolverOptions options)
    : g_(std::move(grid)), frame_(frame), opt_(options) {
  if (g_.ni < 3 || g_.nj < 3 || g_.nk < 1 || g_.x.size() != g_.size())
    throw std::invalid_argument("PotentialSolver: grid sizes inconsistent with the coordinate array");
  if (!g_.two_d && (g_.nk < 4 || g_.station_r.size() != static_cast<std::size_t>(g_.nk)))
    throw std::invalid_argument("PotentialSolver: a 3-D grid needs nk >= 4 and station_r per station");
  if (opt_.dt <= 0) throw std::invalid_argument("SolverOptions.dt must be > 0");
  if (opt_.newton_iterations < 1) throw std::invalid_argument("SolverOptions.newton_iterations must be >= 1");
  if (opt_.steady_cycle < 1 || opt_.steady_dt_min <= 0 || opt_.steady_dt_max < opt_.steady_dt_min)
    throw std::invalid_argument("SolverOptions.steady_*: need cycle >= 1 and 0 < dt_min <= dt_max");
  if (opt_.nu_c < 0 || opt_.mach_c <= 0)
    throw std::invalid_argument("SolverOptions.nu_c >= 0 and mach_c > 0 required");
  dims_ = g_.two_d ? 2 : 3;
  const std::size_t N = g_.size();
  if (g_.xdot.size() != N) g_.xdot.assign(N, Vec3{});
  if (g_.x_ref.size() != N) g_.x_ref = g_.x;
  phi_.assign(N, 0.0);
  rho_.assign(N, 1.0);
  nu_.assign(N, 0.0);
  a2_.assign(N, 1.0);
  res_.assign(N, 0.0);
  rhs_.assign(N, 0.0);
  dphi_.assign(N, 0.0);
  grad_.assign(N, Vec3{});
  for (auto& v : dphi_d_) v.assign(N, 0.0);
  for (auto& v : rt_) v.assign(N, 1.0);
  for (auto& v : uc_) v.assign(N, 0.0);
  gamma_.assign(static_cast<std::size_t>(g_.ni) * g_.nk, 0.0);
  gamma_n_ = gamma_nm1_ = gamma_;
  g_.update_ghost_coordinates();
  ff_pairs_ = far_field_pairs();
  assert(ff_pairs_.size() >= static_cast<std::size_t>(2 * g_.nj + g_.ni - 2) * g_.nk);  // plane blocks first
  kind_.assign(N, NodeKind::Boundary);
  sweep_scale_.assign(N, 0.0);
  stride_[0] = 1;
  stride_[1] = static_cast<std::size_t>(g_.ni);
  stride_[2] = static_cast<std::size_t>(g_.ni) * (g_.nj + 1);
  for (int k = 0; k < g_.nk; ++k)
    for (int j = 0; j < g_.nj; ++j)
      for (int i = 0; i < g_.ni; ++i)
        if (solved(i, j, k))
          kind_[g_.idx(i, j, k)] = j == 0 && dims_ == 3 && is_fold(i, j, k)             ? NodeKind::Fold
                                   : j == 0 && g_.jmin[g_.sidx(i, k)] == JminType::Wall ? NodeKind::Wall
                                   : j == 0 && g_.jmin[g_.sidx(i, k)] == JminType::Cut  ? NodeKind::Cut
                                                                                        : NodeKind::Solved;
  compute_metrics();
  compute_frame_terms();
  for (int k = 0; k < g_.nk; ++k)
    for (int j = 0; j < g_.nj; ++j)
      for (int i = 0; i < g_.ni; ++i)
        if (!is_fold(i, j, k) && !(vol_geo_[g_.idx(i, j, k)] > 0.0))
          throw std::invalid_argument("PotentialSolver: grid is folded or left-handed at (i,j,k) = (" +
                                      std::to_string(i) + "," + std::to_string(j) + "," + std::to_string(k) +
                                      "); (xi, eta, zeta) must be right-handed");
  vol_ = vol_geo_;
  vol_n_ = vol_nm1_ = vol_;
  x_n_ = x_nm1_ = g_.x;
  refresh();
  phi_n_ = phi_nm1_ = phi_;
}

// Leading-edge fold of the collapsed tip slit (C-H grid beyond the tip): the wall line folds back onto
// itself, so the node has no volume (xi and eta differences vanish). It is an unknown with a pure flux
// balance (its faces to the node ahead and to the slit nodes either side are regular), relaxed point-wise
// after the sweeps; its gradient and density are the averages of its two slit neighbours. It used to be
// interpolated from the slit nodes, which made it a mass sink for the flow arriving from ahead: the
// non-lifting hover drifted (mean Phi_t ~ 1e-3) and diverged at t ~ 43 c/a.

bool PotentialSolver::is_fold(int i, int j, int k) const {
  return j == 0 && g_.n_wake > 0 && g_.partner.size() == static_cast<std::size_t>(g_.ni) &&
         g_.partner[i] == i && g_.jmin[g_.sidx(i, k)] == JminType::Cut;
}

bool PotentialSolver::solved(int i, int j, int k) const {
  if (i <= 0 || i >= g_.ni - 1 || j < 0 || j >= g_.nj - 1) return false;
  if (dims_ == 3 && (k <= 0 || k >= g_.nk - 1)) return false;
  if (j == 0 && g_.jmin[g_.sidx(i, k)] == JminType::Fixed) return false;
  return true;
}

void PotentialSolver::compute_metrics() {
  ScopedTimer timer(times_.metrics);
  const Grid& g = g_;
  const std::size_t N = g.size();
  NodeVec3Array(&dx)[3] = metric_dx_;  // every entry is written below
  for (auto& v : dx) v.resize(N);
  s0_.resize(N);
  s1_.resize(N);
  s2_.resize(N);
  vol_geo_.resize(N);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g.nk; ++k)
    for (int j = -1; j < g.nj; ++j) node_metrics_row(j, k);
  compute_cell_centres();
  // The loops below write the same faces at every update and the others stay at the zeros of the
  // first resize: no refill per moving-grid step (it was ~0.6 ms of memset per step on 97x16x32).
  for (int d = 0; d < 3; ++d) {
    Faces& F = f_[d];
    F.a0.resize(N);
    F.a1.resize(N);
    F.a2.resize(N);
    F.area.resize(N);
  }
  each_face_row([this](int d, int j, int k) { face_metrics_row(d, j, k); });
}

// row(d, j, k) for the rows of faces of every direction (the faces between the nodes of row (j, k) and
// their neighbours along d), the three directions row by row, so a row's node data are read once for
// all its faces.
template <class Row>
void PotentialSolver::each_face_row(Row row) const {
  const Grid& g = g_;
  const int dirs = dims_ == 3 ? 3 : 2;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g.nk; ++k)
    for (int j = -1; j < g.nj; ++j)
      for (int d = 0; d < dirs; ++d)
        if (!(d == 2 && k == g.nk - 1) && !(d == 1 && j == g.nj - 1)) row(d, j, k);
}

namespace {

// line_diff's stencil at index c of a line [lo, hi] with stride s, if it has three points or more.
bool line_stencil(int c, int lo, int hi, std::size_t s, detail::LineStencil& l) {
  if (hi - lo + 1 < 3) return false;
  const auto o = static_cast<std::ptrdiff_t>(s);
  if (c > lo && c < hi)
    l = {0.0, 1.0, -1.0, o, -o};
  else if (c == lo)
    l = {-3.0, 4.0, -1.0, o, 2 * o};
  else
    l = {3.0, -4.0, 1.0, -o, -2 * o};
  return true;
}

}  // namespace

// Node tangents (line_diff of x), area vectors and geometric volume of the nodes of row (j, k).
void PotentialSolver::node_metrics_row(int j, int k) {
  const Grid& g = g_;
  NodeVec3Array(&dx)[3] = metric_dx_;
  const auto node = [&](int i) {
    const std::size_t n = g.idx(i, j, k);
    dx[0][n] = line_diff(g.x.data(), n, stride_[0], i, 0, g.ni - 1);
    dx[1][n] = line_diff(g.x.data(), n, stride_[1], j, -1, g.nj - 1);
    dx[2][n] = dims_ == 2 ? Vec3{1, 0, 0} : line_diff(g.x.data(), n, stride_[2], k, 0, g.nk - 1);
    s0_[n] = cross(dx[1][n], dx[2][n]);
    s1_[n] = cross(dx[2][n], dx[0][n]);
    s2_[n] = cross(dx[0][n], dx[1][n]);
    vol_geo_[n] = dot(dx[0][n], s0_[n]);
  };
  const std::size_t n0 = g.idx(0, j, k);
  detail::NodeMetricsRow row{&g.x[n0], &dx[0][n0], &dx[1][n0],    &dx[2][n0], &s0_[n0],
                             &s1_[n0], &s2_[n0],   &vol_geo_[n0], {},         {}};
  const bool kernel = dims_ == 3 && g.ni >= 3 && line_stencil(j, -1, g.nj - 1, stride_[1], row.l1) &&
                      line_stencil(k, 0, g.nk - 1, stride_[2], row.l2);
  if (!kernel) {
    for (int i = 0; i < g.ni; ++i) node(i);
    return;
  }
  node(0);
  detail::node_metrics_span(row, 1, g.ni - 1);
  node(g.ni - 1);
}

// Area vector of the wall face of the wall node (i, 0, k)'s half cell (pointing into the flow). In 3-D
// it closes the half cell: its upper eta face plus the upper halves of its xi and zeta faces; with the
// node metric instead, a rigidly translating grid changed the wall nodes' GCL volumes every step
// (div_grid != 0) and the moving blade drifted away from the blade at rest in a moving frame.
Vec3 PotentialSolver::wall_face_area(int i, int k) const {
  const Grid& g = g_;
  const std::size_t n = g.idx(i, 0, k);
  if (dims_ == 2) return s1_[n];
  Vec3 s = f_[1].area[n];
  for (int d : {0, 2}) s += 0.5 * (f_[d].area[n] - f_[d].area[g.idx(i - (d == 0), 0, k - (d == 2))]);
  return s;
}

// Centre of the grid cell whose lowest corner is (i, j, k) (mean of its 8 corners).
Vec3 PotentialSolver::cell_centre(int i, int j, int k) const {
  Vec3 c{};
  for (int dk = 0; dk < 2; ++dk)
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) c += g_.x[g_.idx(i + di, j + dj, k + dk)];
  return 0.125 * c;
}

// cell_centre of every 3-D grid cell, stored at its lowest corner (each dual face uses four).
void PotentialSolver::compute_cell_centres() {
  const Grid& g = g_;
  if (dims_ != 3) return;
  centres_.resize(g.size());
  const auto s1 = static_cast<std::ptrdiff_t>(stride_[1]), s2 = static_cast<std::ptrdiff_t>(stride_[2]);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g.nk - 1; ++k)
    for (int j = -1; j < g.nj - 1; ++j) {
      const std::size_t n0 = g.idx(0, j, k);
      const Vec3* __restrict x = &g.x[n0];
      Vec3* __restrict c = &centres_[n0];
      for (int i = 0; i < g.ni - 1; ++i) {  // cell_centre's sum, in its order
        const Vec3* p = x + i;
        Vec3 sum{};
        for (const std::ptrdiff_t o : {std::ptrdiff_t{0}, s1, s2, s1 + s2}) sum += p[o], sum += p[o + 1];
        c[i] = 0.125 * sum;
      }
    }
}

// Face metrics of the d-faces of row (j, k). The face's area vector closes the node's cell: the dual
// face through the centres of the four grid cells around the edge (3-D; in 2-D it equals S[d]). The
// gradient stays the one reconstructed from the face differences (exact for linear Phi), so a uniform
// flow gives face fluxes S_dual . grad Phi that cancel in every cell on any grid. Where a surrounding
// cell does not exist (faces on the grid boundary, which no solved node's balance uses), S[d].
void PotentialSolver::face_metrics_row(int d, int j, int k) {
  const Grid& g = g_;
  const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
  const std::size_t n0 = g.idx(0, j, k);
  Faces& F = f_[d];
  const detail::FaceMetricsRow row{&g.x[n0],
                                   &metric_dx_[0][n0],
                                   &metric_dx_[1][n0],
                                   &metric_dx_[2][n0],
                                   dims_ == 3 ? &centres_[n0] : nullptr,
                                   &F.area[n0],
                                   &F.a0[n0],
                                   &F.a1[n0],
                                   &F.a2[n0],
                                   static_cast<std::ptrdiff_t>(stride_[d]),
                                   static_cast<std::ptrdiff_t>(stride_[d1]),
                                   static_cast<std::ptrdiff_t>(stride_[d2])};
  const int iend = g.ni - (d == 0 ? 1 : 0);
  // the dual face needs the cells on both sides along d1 and d2; along j and k that holds per row
  const auto inside = [&](int dir, int c) {
    const int lo[3] = {0, -1, 0}, hi[3] = {g.ni - 1, g.nj - 1, g.nk - 1};
    return c - 1 >= lo[dir] && c + 1 <= hi[dir];
  };
  bool row_dual = dims_ == 3;
  for (const int dir : {d1, d2})
    if (dir == 1)
      row_dual = row_dual && inside(1, j);
    else if (dir == 2)
      row_dual = row_dual && inside(2, k);
  if (!row_dual || d == 0) {
    detail::face_metrics_span(d, row, 0, iend, row_dual);
    return;
  }
  detail::face_metrics_span(d, row, 0, 1, false);  // i = 0 and ni - 1: no cell beyond along xi
  detail::face_metrics_span(d, row, 1, iend - 1, true);
  detail::face_metrics_span(d, row, iend - 1, iend, false);
}

// Frame and grid volume fluxes of the d-faces of row (j, k): wf = S . V_frame(face centre), wg = S . the
// face's mean grid velocity, w their sum. Rows of pointers, so the loop streams (it was a tenth of a
// moving-grid step as an (i, j, k) loop); the arithmetic is that of the Vec3 form.
void PotentialSolver::frame_flux_row(int d, int j, int k) {
  const Grid& g = g_;
  const std::size_t n0 = g.idx(0, j, k);
  const auto s = static_cast<std::ptrdiff_t>(stride_[d]);
  const Vec3* __restrict x = &g.x[n0];
  const Vec3* __restrict xd = &g.xdot[n0];
  const Vec3* __restrict S = &f_[d].area[n0];
  double* __restrict wf = &frame_flux_[d][n0];
  double* __restrict wg = &f_[d].wg[n0];
  double* __restrict w = &f_[d].w[n0];
  const FrameMotion frame = frame_;
  const int iend = g.ni - (d == 0 ? 1 : 0);
  for (int i = 0; i < iend; ++i) {
    const Vec3 xm = 0.5 * (x[i] + x[i + s]);
    wf[i] = dot(S[i], frame.at(xm));
    wg[i] = dot(S[i], 0.5 * (xd[i] + xd[i + s]));
    w[i] = wf[i] + wg[i];
  }
}

// Discrete divergences of the frame and grid fluxes at the solved nodes of row (j, k), with the stencil
// of the mass flux (wall reflection in eta).
void PotentialSolver::frame_divergence_row(int j, int k) {
  const Grid& g = g_;
  const NodeArray(&wf)[3] = frame_flux_;
  if (j > 0 && j < g.nj - 1 && (dims_ == 2 || (k > 0 && k < g.nk - 1)) && g.ni > 2) {
    // an interior row: every node inside its far-field ends is solved and off the wall (as below)
    const std::size_t n0 = g.idx(1, j, k), n1 = g.idx(g.ni - 1, j, k);
    const double *wf0 = wf[0].data(), *wf1 = wf[1].data(), *wf2 = wf[2].data();
    const double *wg0 = f_[0].wg.data(), *wg1 = f_[1].wg.data(), *wg2 = f_[2].wg.data();
    const std::size_t s1 = stride_[1], s2 = stride_[2];
    for (std::size_t n = n0; n < n1; ++n) {
      double df = 0, dg = 0;
      df += wf0[n] - wf0[n - 1];
      dg += wg0[n] - wg0[n - 1];
      df += wf1[n] - wf1[n - s1];
      dg += wg1[n] - wg1[n - s1];
      if (dims_ == 3) {
        df += wf2[n] - wf2[n - s2];
        dg += wg2[n] - wg2[n - s2];
      }
      div_frame_[n] = df;
      div_grid_[n] = dg;
    }
    return;
  }
  for (int i = 0; i < g.ni; ++i) {
    if (!solved(i, j, k)) continue;
    const std::size_t n = g.idx(i, j, k);
    const bool wall = j == 0 && g.jmin[g.sidx(i, k)] == JminType::Wall;
    double df = 0, dg = 0;
    for (int d = 0; d < dims_; ++d) {
      const std::size_t m = n - stride_[d];
      if (d == 1 && wall) {
        // Half cell on the wall: the wall face is part of the closed cell. Its frame and grid
        // fluxes must be included, or the correction re-injects the onset flow through the
        // body (the wall becomes transparent to V_f; this was the zero-lift bug).
        const Vec3 S1 = wall_face_area(i, k);
        df += 2 * (wf[d][n] - dot(S1, frame_.at(g.x[n])));
        dg += 2 * (f_[d].wg[n] - dot(S1, g.xdot[n]));
      } else {
        df += wf[d][n] - wf[d][m];
        dg += f_[d].wg[n] - f_[d].wg[m];
      }
    }
    div_frame_[n] = df;
    div_grid_[n] = dg;
  }
}

void PotentialSolver::compute_frame_terms() {
  ScopedTimer timer(times_.metrics);
  const Grid& g = g_;
  const std::size_t N = g.size();
  for (int d = 0; d < 3; ++d) {
    Faces& F = f_[d];
    F.w.resize(N);  // as in compute_metrics: unwritten entries keep the zeros of the first resize
    F.wg.resize(N);
    frame_flux_[d].resize(N);
  }
  each_face_row([this](int d, int j, int k) { frame_flux_row(d, j, k); });
  div_frame_.resize(N);  // written at the solved nodes only, zero elsewhere from the first resize
  div_grid_.resize(N);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g.nk; ++k)
    for (int j = 0; j < g.nj; ++j) frame_divergence_row(j, k);
  compute_far_field_geometry();
  // Node frame and grid velocities in staggered storage for the density kernel, which streams them
  // with the solver's arrays (the Grid's own arrays are not staggered: node_array.hpp).
  node_vf_.resize(N);
  node_xdot_.resize(N);
  const FrameMotion frame = frame_;
  bool at_rest = true;
#pragma omp parallel for schedule(static) reduction(&& : at_rest)
  for (std::size_t n = 0; n < N; ++n) {
    node_vf_[n] = frame.at(g.x[n]);
    node_xdot_[n] = g.xdot[n];
    at_rest = at_rest && g.xdot[n].x == 0 && g.xdot[n].y == 0 && g.xdot[n].z == 0;
  }
  grid_at_rest_ = at_rest;
}

void PotentialSolver::set_frame(const FrameMotion& f) {
  frame_ = f;
  compute_frame_terms();
}

void PotentialSolver::set_grid_positions(const std::vector<Vec3>& x_next) {
  if (x_next.size() != g_.size()) throw std::invalid_argument("set_grid_positions: size mismatch");
  // The velocity at t^{n+1}, where the step evaluates Phi_t and the wall condition: the midpoint
  // velocity (x^{n+1} - x^n) / dt in a BDF2 step lags the motion by half a step (a plunging section's
  // lift lagged Theodorsen by 2.8 deg at 64 steps per period).
  const bool bdf2 = opt_.time_scheme == TimeScheme::BDF2 && have_nm1_;
  const double c1 = (bdf2 ? 1.5 : 1.0) / opt_.dt, c0 = (bdf2 ? -2.0 : -1.0) / opt_.dt;
  const double cm = bdf2 ? 0.5 / opt_.dt : 0.0;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g_.nk; ++k)
    for (int j = 0; j < g_.nj; ++j)
      for (int i = 0; i < g_.ni; ++i) {
        const std::size_t n = g_.idx(i, j, k);
        g_.xdot[n] = c1 * x_next[n] + c0 * x_n_[n] + cm * x_nm1_[n];
        g_.x[n] = x_next[n];
      }
  g_.update_ghost_coordinates();
  compute_metrics();
  compute_frame_terms();
  grid_moving_ = true;
}

Vec3 PotentialSolver::node_gradient(std::size_t n) const {
  return (1.0 / vol_geo_[n]) * (dphi_d_[0][n] * s0_[n] + dphi_d_[1][n] * s1_[n] + dphi_d_[2][n] * s2_[n]);
}

double PotentialSolver::mach(std::size_t n) const {
  const Vec3 q = relative_velocity(n) - g_.xdot[n];
  return std::sqrt(dot(q, q) / std::max(a2_[n], 1e-12));
}

Vec3 PotentialSolver::relative_velocity(std::size_t n) const { return grad_[n] - frame_.at(g_.x[n]); }

// Planes are independent: a ghost reads rows j >= 0 (of planes k - 1 .. k + 1 at the wall) and writes
// only row -1.
void PotentialSolver::update_ghost_phi() {
  const Grid& g = g_;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g.nk; ++k)
    for (int i = 0; i < g.ni; ++i) {
      const JminType t = g.jmin[g.sidx(i, k)];
      const std::size_t n0 = g.idx(i, 0, k), n1 = g.idx(i, 1, k), ng = g.idx(i, -1, k);
      if (t == JminType::Cut) {
        const int p = g.partner[i];
        const double jump = i < g.ni / 2 ? gamma_[g.sidx(i, k)] : -gamma_[g.sidx(p, k)];
        phi_[ng] = phi_[g.idx(p, 1, k)] + jump;
      } else if (t == JminType::Wall) {
        const double d0 = diff(phi_, g, i, 0, k, 0);
        const double d2 = dims_ == 2 ? 0.0 : diff(phi_, g, i, 0, k, 2);
        const Vec3& S1 = s1_[n0];
        // the induced velocity the grid does not resolve acts as a surface velocity: (grad Phi - V_f -
        // xdot) . n = -v_i . n, i.e. transpiration through the wall
        const Vec3 vs = frame_.at(g.x[n0]) + g.xdot[n0] - induced_at(k);
        const double d1 =
            (vol_geo_[n0] * dot(S1, vs) - dot(S1, s0_[n0]) * d0 - dot(S1, s2_[n0]) * d2) / dot(S1, S1);
        phi_[ng] = phi_[n1] - 2.0 * d1;
      } else {
        phi_[ng] = 2.0 * phi_[n0] - phi_[n1];
      }
    }
}

void PotentialSolver::update_circulation(bool steady) {
  const Grid& g = g_;
  if (g.n_wake == 0) return;
  const int iu = g.i_te_upper(), il = g.i_te_lower();
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g.nk; ++k) {
    double* G = &gamma_[g.sidx(0, k)];
    if (g.jmin[g.sidx(iu + 1, k)] != JminType::Wall) {
      for (int i = 0; i < g.ni; ++i) G[i] = 0.0;
      continue;
    }
    // Kutta condition: the TE node pair are wall nodes (two storage nodes at one point, each with its
    // own half-cell balance); the jump between them is the circulation shed into the cut.
    const double gte = phi_[g.idx(iu, 0, k)] - phi_[g.idx(il, 0, k)];
    G[iu] = gte;
    for (int i = iu - 1; i >= 0; --i) {
      if (steady) {
        G[i] = gte;
        continue;
      }
      const std::size_t nu = g.idx(i, 0, k), nl = g.idx(g.partner[i], 0, k);
      const Vec3 es = g.x[g.idx(i, 0, k)] - g.x[g.idx(i + 1, 0, k)];
      const double ds = norm(es);
      const Vec3 qm = 0.5 * (relative_velocity(nu) - g.xdot[nu] + relative_velocity(nl) - g.xdot[nl]);
      const double ub = dot(qm, es) / ds;
      const bool bdf2 = opt_.time_scheme == TimeScheme::BDF2 && have_nm1_;
      const double gs =
          bdf2 ? (4.0 * gamma_n_[g.sidx(i, k)] - gamma_nm1_[g.sidx(i, k)]) / 3.0 : gamma_n_[g.sidx(i, k)];
      const double ct = 1.0 / dtau_eff_;
      if (ub <= 0)
        G[i] = (ct * gs) / ct;  // no convection against the cut direction
      else
        G[i] = (ct * gs + ub / ds * G[i + 1]) / (ct + ub / ds);
    }
  }
}

void PotentialSolver::enforce_cut_jumps() {
  const Grid& g = g_;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g.nk; ++k)
    for (int i = 0; i < g.ni / 2; ++i) {
      if (g.jmin[g.sidx(i, k)] != JminType::Cut) continue;
      if (opt_.far_field == FarFieldType::Fixed && !solved(i, 0, k)) continue;
      const int p = g.partner[i];
      if (p == i) continue;
      const double G = gamma_[g.sidx(i, k)];
      double& pu = phi_[g.idx(i, 0, k)];
      double& pl = phi_[g.idx(p, 0, k)];
      pu = 0.5 * (pu + pl + G);
      pl = pu - G;
    }
}

double PotentialSolver::phi_far(std::size_t n) const {
  if (dims_ == 3 || g_.n_wake == 0) return 0.0;
  const Grid& g = g_;
  const double G = gamma_[g.sidx(0, 0)];  // circulation at the downstream end of the cut
  if (G == 0.0) return 0.0;
  const Vec3 qinf = -frame_.at(Vec3{0, 0, 0});
  const double M = std::hypot(qinf.y, qinf.z);
  const double beta = std::sqrt(std::max(1.0 - M * M, 0.01));
  const Vec3 te = g.x[g.idx(g.i_te_upper(), 0, 0)];
  const Vec3 end = g.x[g.idx(0, 0, 0)];
  Vec3 ec = end - te;
  ec *= 1.0 / norm(ec);
  const Vec3 ecn{0.0, ec.z, -ec.y};
  // vortex at the quarter chord
  const Vec3 le = g.x[g.idx(g.ni / 2, 0, 0)];
  const Vec3 c = le + 0.25 * (te - le);
  const Vec3 r = g.x[n] - c;
  const int i = static_cast<int>(n % g.ni);
  const int j = static_cast<int>((n / g.ni) % (g.nj + 1)) - 1;
  double ta = std::atan2(dot(r, ecn), dot(r, ec));
  if (j <= 0 && (i < g.n_wake || i > g.ni - 1 - g.n_wake))
    ta = i < g.ni / 2 ? 0.0 : 2 * kPi;
  else if (ta < 0)
    ta += 2 * kPi;
  Vec3 ed = M > 0 ? (1.0 / M) * qinf : ec;
  const double delta = std::atan2(dot(ed, ecn), dot(ed, ec));
  const double ts = ta - delta;
  const double tpg = ts + wrap_pi(std::atan2(beta * std::sin(ts), std::cos(ts)) - ts);
  return G * (0.5 - (tpg + delta) / (2 * kPi));
}

// Value a far-field node b should take, with c its inward neighbour along the grid line at the
// distance dn in the unit direction e (c to b), and its sensitivity to Phi_c.
PotentialSolver::FarFieldRow PotentialSolver::far_field_row(std::size_t b, std::size_t c, const Vec3& e,
                                                            double dn, bool steady,
                                                            const Tangential& t) const {
  const Grid& g = g_;
  if (dims_ == 3 && b < g.idx(0, 0, 1) && c >= g.idx(0, -1, 1)) return {phi_[c], 1.0};  // root: dPhi/dr = 0
  const double fb = phi_far(b), fc = phi_far(c);
  if (opt_.far_field == FarFieldType::Dirichlet) return {fb, 0.0};
  const double qn = dot(grad_[b] - node_vf_[b], e);
  const double a = std::sqrt(std::max(a2_[b], 1e-12));
  if (qn <= -a) return {fb, 0.0};
  const double pc = phi_[c] - fc;
  const double cn = (qn + a) / dn;
  if (steady) {
    // Steady limit of the condition below: (q_n + a) Phi_n + q_t . grad Phi = 0 (of the disturbance
    // beyond the vortex), which leaves the level of Phi free when every face is subsonic. The Newton
    // path pins it by taking the Dirichlet value on inflow faces (q_n < 0).
    if (opt_.steady_method == SteadyMethod::Newton && qn < 0) return {fb, 0.0};
    return {fb + (cn * pc + t.upwind) / (cn + t.weight), cn / (cn + t.weight)};
  }
  // Phi_t + q_t . grad Phi + (q_n + a) Phi_n = 0: implicit in time and in the normal difference,
  // upwind and point-implicit along the boundary. Without the tangential convection, the boundaries
  // outboard of the sonic cylinder (relative flow along them faster than sound) held the disturbance
  // in place: the transonic hover drifted (Caradonna-Tung 2500 rpm: thrust +3 % over 2500 steps, the
  // change per step growing at the far corner) and depended on where the radial boundary was (1.1R:
  // 1032 N, 1.5R: ~945 N and drifting; with it 918 and 901.5 N, settled).
  const bool bdf2 = opt_.time_scheme == TimeScheme::BDF2 && have_nm1_;
  const double ct = 1.0 / dtau_eff_;
  const double ps = (bdf2 ? (4.0 * phi_n_[b] - phi_nm1_[b]) / 3.0 : phi_n_[b]) - fb;
  const double den = ct + cn + t.weight;
  return {fb + (ct * ps + cn * pc + t.upwind) / den, cn / den};
}

// q_t . grad Phi at the boundary node of far-field pair p as sum_t |U_t| (Phi_b - Phi_up,t): U_t are the
// contravariant components of the relative velocity in the boundary's own grid directions (the dual
// basis of ff_basis_), Phi_up,t the upwind neighbour along t (3-D: the disturbance is Phi itself).
PotentialSolver::Tangential PotentialSolver::tangential_upwind(std::size_t p) const {
  if (ff_basis_.empty()) return {};
  const TangentialBasis& tb = ff_basis_[p];
  const std::size_t b = ff_pairs_[p].first;
  const Vec3 q = grad_[b] - node_vf_[b] - node_xdot_[b];
  Tangential out;
  for (int m = 0; m < tb.count; ++m) {
    const double U = dot(tb.dual[m], q);
    const bool from_below = U > 0;
    if (U == 0 || !(tb.has[m] & (from_below ? 1 : 2))) continue;  // no upwind neighbour along the boundary
    out.weight += std::abs(U);
    out.upwind += std::abs(U) * phi_[from_below ? b - tb.stride[m] : b + tb.stride[m]];
  }
  return out;
}

// The boundary's own grid directions at pair p's boundary node: the dual basis of the node tangents
// (U_t = dual_t . q) and which neighbours along them exist (3-D grids). Where the tangents are
// degenerate (the tip-slit fold) the term is left out.
PotentialSolver::TangentialBasis PotentialSolver::tangential_basis(std::size_t p) const {
  const Grid& g = g_;
  TangentialBasis tb;
  const auto [b, c] = ff_pairs_[p];
  const std::size_t gap = b > c ? b - c : c - b;
  int t[2], nt = 0;
  for (int d = 0; d < 3; ++d)
    if (gap != stride_[d]) t[nt++] = d;
  const Vec3 &a0 = metric_dx_[t[0]][b], &a1 = metric_dx_[t[1]][b];
  const double g00 = dot(a0, a0), g01 = dot(a0, a1), g11 = dot(a1, a1), det = g00 * g11 - g01 * g01;
  if (!(det > 1e-6 * g00 * g11)) return tb;
  tb.dual[0] = (1.0 / det) * (g11 * a0 - g01 * a1);
  tb.dual[1] = (1.0 / det) * (g00 * a1 - g01 * a0);
  const int at[3] = {static_cast<int>(b % g.ni), static_cast<int>((b / g.ni) % (g.nj + 1)) - 1,
                     static_cast<int>(b / stride_[2])};
  const int last[3] = {g.ni - 1, g.nj - 1, g.nk - 1};
  for (int m = 0; m < 2; ++m) {
    tb.stride[m] = stride_[t[m]];
    tb.has[m] = static_cast<std::uint8_t>((at[t[m]] > 0 ? 1 : 0) | (at[t[m]] < last[t[m]] ? 2 : 0));
  }
  tb.count = 2;
  return tb;
}

double PotentialSolver::far_field_value(std::size_t b, std::size_t c, bool steady) const {
  Vec3 e = g_.x[b] - g_.x[c];
  const double dn = norm(e);
  e *= 1.0 / dn;
  return far_field_row(b, c, e, dn, steady, Tangential{}).value;  // 2-D only (steady Newton)
}

PotentialSolver::FarFieldRow PotentialSolver::far_field_row(std::size_t p, bool steady) const {
  const auto [b, c] = ff_pairs_[p];
  return far_field_row(b, c, ff_dir_[p], ff_dist_[p], steady, tangential_upwind(p));
}

// Directions and lengths of the far-field pairs and their tangential bases, once per grid position.
void PotentialSolver::compute_far_field_geometry() {
  ff_dir_.resize(ff_pairs_.size());
  ff_dist_.resize(ff_pairs_.size());
  // 2-D grids have no tangential term: the Newton step's Jacobian pairs each boundary node with its
  // inward neighbour only (and the airfoil far field is subsonic)
  ff_basis_.resize(dims_ == 3 ? ff_pairs_.size() : 0);
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < ff_pairs_.size(); ++p) {
    Vec3 e = g_.x[ff_pairs_[p].first] - g_.x[ff_pairs_[p].second];
    ff_dist_[p] = norm(e);
    ff_dir_[p] = (1.0 / ff_dist_[p]) * e;
    if (dims_ == 3) ff_basis_[p] = tangential_basis(p);
  }
}

std::vector<std::pair<std::size_t, std::size_t>> PotentialSolver::far_field_pairs() const {
  const Grid& g = g_;
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (int k = 0; k < g.nk; ++k) {
    for (int j = 0; j < g.nj; ++j) {
      out.emplace_back(g.idx(0, j, k), g.idx(1, j, k));
      out.emplace_back(g.idx(g.ni - 1, j, k), g.idx(g.ni - 2, j, k));
    }
    for (int i = 1; i < g.ni - 1; ++i) out.emplace_back(g.idx(i, g.nj - 1, k), g.idx(i, g.nj - 2, k));
  }
  if (dims_ == 3)
    for (int j = 0; j < g.nj - 1; ++j)
      for (int i = 1; i < g.ni - 1; ++i) {
        out.emplace_back(g.idx(i, j, 0), g.idx(i, j, 1));                // root plane
        out.emplace_back(g.idx(i, j, g.nk - 1), g.idx(i, j, g.nk - 2));  // outer radial plane
      }
  return out;
}

// far_field_pairs() lists the pairs of each k plane in one block, then the root and outer planes. A
// plane's inward neighbours lie in that plane, and a few are boundary nodes set later in the block
// (corners), so each block runs in order on one thread; the root/outer pairs read only interior nodes
// but some plane pairs read their boundary nodes, so they follow all planes. The tangential terms read
// boundary neighbours in other blocks: they are taken from the values before the update, so the
// result does not depend on the thread count.
void PotentialSolver::apply_boundary_conditions(bool steady) {
  if (opt_.far_field == FarFieldType::Fixed) return;
  const std::size_t block = static_cast<std::size_t>(2 * g_.nj + g_.ni - 2);
  const std::size_t planes = block * g_.nk, pairs = ff_pairs_.size();
  ff_tangential_.resize(pairs);
  const auto set = [&](std::size_t p) {
    const auto [b, c] = ff_pairs_[p];
    phi_[b] = far_field_row(b, c, ff_dir_[p], ff_dist_[p], steady, ff_tangential_[p]).value;
  };
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (std::size_t p = 0; p < pairs; ++p) ff_tangential_[p] = tangential_upwind(p);
#pragma omp for schedule(static)
    for (int k = 0; k < g_.nk; ++k)
      for (std::size_t p = k * block; p < (k + 1) * block; ++p) set(p);
#pragma omp for schedule(static)
    for (std::size_t p = planes; p < pairs; ++p) set(p);
  }
}

// Node differences of Phi along d for the row (j, k) (j = -1 is the ghost row): central inside, diff()'s
// one-sided ends. Along eta and zeta the whole row has one stencil; inside a line it is the central
// difference, which then runs as a plain loop (the same operations as line_diff's).
void PotentialSolver::row_differences(int j, int k) {
  const Grid& g = g_;
  const double* phi = phi_.data();
  const std::size_t n0 = g.idx(0, j, k), s1 = stride_[1], s2 = stride_[2];
  double *d0 = dphi_d_[0].data(), *d1 = dphi_d_[1].data(), *d2 = dphi_d_[2].data();
  const auto central = [phi](double* __restrict d, std::size_t a, std::size_t b, std::size_t s) {
    for (std::size_t n = a; n < b; ++n) d[n] = (phi[n + s] - phi[n - s]) * 0.5;
  };
  const std::size_t end = n0 + static_cast<std::size_t>(g.ni);
  if (g.ni >= 3) {
    d0[n0] = line_diff(phi, n0, 1, 0, 0, g.ni - 1);
    central(d0, n0 + 1, end - 1, 1);
    d0[end - 1] = line_diff(phi, end - 1, 1, g.ni - 1, 0, g.ni - 1);
  } else {
    for (int i = 0; i < g.ni; ++i) d0[n0 + i] = line_diff(phi, n0 + i, 1, i, 0, g.ni - 1);
  }
  if (j > -1 && j < g.nj - 1)
    central(d1, n0, end, s1);
  else
    for (int i = 0; i < g.ni; ++i) d1[n0 + i] = line_diff(phi, n0 + i, s1, j, -1, g.nj - 1);
  if (dims_ == 2)
    std::fill(d2 + n0, d2 + end, 0.0);
  else if (k > 0 && k < g.nk - 1)
    central(d2, n0, end, s2);
  else
    for (int i = 0; i < g.ni; ++i) d2[n0 + i] = line_diff(phi, n0 + i, s2, k, 0, g.nk - 1);
}

// Gradient, Bernoulli density, switch and contravariant velocities of the nodes of plane k (j >= 0),
// from the node differences of the plane; the ghost row takes its source node's values.
namespace {

// The fold node i of a row: mean gradient of its slit neighbours, no contravariant velocities.
void fold_density(const detail::DensityRow& row, int i, const detail::DensityParams& prm) {
  row.grad[i] = 0.5 * (row.grad[i - 1] + row.grad[i + 1]);
  const auto at = [i](auto* p) { return p + i; };
  const detail::DensityRow one{at(row.d0),    at(row.d1),      at(row.d2),   at(row.s0),   at(row.s1),
                               at(row.s2),    at(row.vol),     at(row.vf),   at(row.xdot), at(row.phi),
                               at(row.phi_n), at(row.phi_nm1), at(row.grad), at(row.a2),   at(row.rho),
                               at(row.m2),    at(row.uc0),     at(row.uc1),  at(row.uc2)};
  detail::density_from_gradients(one, 1, prm);
  row.uc0[i] = row.uc1[i] = row.uc2[i] = 0.0;
}

}  // namespace

void PotentialSolver::plane_density(int k, bool steady, bool residual_inputs) {
  const Grid& g = g_;
  detail::DensityParams prm;
  prm.time_levels = steady ? 0 : (opt_.time_scheme == TimeScheme::BDF2 && have_nm1_) ? 3 : 2;
  prm.dt = opt_.dt;
  prm.span = dims_ == 3;
  prm.gm1 = kGm1;
  prm.arg_floor = kArgFloor;
  prm.residual_inputs = residual_inputs;
  prm.grid_at_rest = grid_at_rest_;
  const double M2c = opt_.mach_c * opt_.mach_c;
  const auto ni = static_cast<std::size_t>(g.ni);
  for (int j = 0; j < g.nj; ++j) {
    const std::size_t n0 = g.idx(0, j, k);
    const detail::DensityRow row{&dphi_d_[0][n0], &dphi_d_[1][n0], &dphi_d_[2][n0], &s0_[n0],
                                 &s1_[n0],        &s2_[n0],        &vol_geo_[n0],   &node_vf_[n0],
                                 &node_xdot_[n0], &phi_[n0],       &phi_n_[n0],     &phi_nm1_[n0],
                                 &grad_[n0],      &a2_[n0],        &rho_[n0],       &nu_[n0],
                                 &uc_[0][n0],     &uc_[1][n0],     &uc_[2][n0]};
    detail::density_row(row, ni, prm);
    // the fold node (also on unsolved boundary planes) takes the mean gradient of its slit neighbours
    for (int i = 1; j == 0 && dims_ == 3 && i + 1 < g.ni; ++i)
      if (is_fold(i, 0, k)) fold_density(row, i, prm);
    // nu_ holds M^2 here; the switch for the whole row
    if (residual_inputs) detail::switch_from_mach2(&nu_[n0], ni, opt_.nu_c, M2c, opt_.switch_smoothing);
  }
  for (int i = 0; i < g.ni; ++i) {
    const std::size_t ng = g.idx(i, -1, k);
    const std::size_t src =
        g.jmin[g.sidx(i, k)] == JminType::Cut ? g.idx(g.partner[i], 1, k) : g.idx(i, 1, k);
    rho_[ng] = rho_[src];
    nu_[ng] = nu_[src];
    a2_[ng] = a2_[src];
  }
}

void PotentialSolver::compute_density(bool steady, bool residual_inputs) {
  // contiguous blocks of planes, as in the flux, balance and sweep passes, so each thread reads what
  // it wrote (round-robin planes balanced the scalar switch of the near-sonic outboard planes, but
  // cost more in cache traffic once the switch was vectorised; dynamic scheduling was slower still)
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g_.nk; ++k) {
    for (int j = -1; j < g_.nj; ++j) row_differences(j, k);
    plane_density(k, steady, residual_inputs);
  }
}

void PotentialSolver::refresh() {
  update_circulation(true);
  enforce_cut_jumps();
  update_ghost_phi();
  compute_density(true);
  mass_cur_.assign(g_.size(), 0.0);
  for (std::size_t n = 0; n < g_.size(); ++n) mass_cur_[n] = rho_[n] * vol_[n];
  mass_n_ = mass_nm1_ = mass_cur_;
  phi_n_ = phi_nm1_ = phi_;
  gamma_n_ = gamma_nm1_ = gamma_;
  have_nm1_ = false;
  x_nm1_ = x_n_;
  x_levels_equal_ = true;
}

// Biased face density rt_ and mass flux of the d-faces n + e_d / 2 of the row (j, k), i in [0, iend)
// (faces inside the grid only). The artificial density is upwind in xi always, in zeta optionally; c_d
// is the node's index along d (i for xi), lim_d its last value.
template <int D>
void PotentialSolver::row_fluxes(int j, int k) {
  const Grid& g = g_;
  const Faces& F = f_[D];
  const double *phi = phi_.data(), *rho = rho_.data(), *nu = nu_.data();
  const double *d0 = dphi_d_[0].data(), *d1 = dphi_d_[1].data(), *d2 = dphi_d_[2].data();
  const double *a0 = F.a0.data(), *a1 = F.a1.data(), *a2 = F.a2.data(), *w = F.w.data();
  double* __restrict rt = rt_[D].data();
  double* __restrict fl = scratch_flux_[D].data();
  const std::size_t s = stride_[D], n0 = g.idx(0, j, k);
  const int lim = D == 0 ? g.ni - 1 : D == 1 ? g.nj - 1 : g.nk - 1;
  const bool bias = D == 0 || (D == 2 && opt_.bias_span);
  const int iend = D == 0 ? g.ni - 1 : g.ni;
  const detail::FluxRow row{phi + n0,
                            rho + n0,
                            nu + n0,
                            d0 + n0,
                            d1 + n0,
                            d2 + n0,
                            a0 + n0,
                            a1 + n0,
                            a2 + n0,
                            w + n0,
                            rt + n0,
                            fl + n0,
                            static_cast<std::ptrdiff_t>(s)};
  if (D == 0 && bias) {  // the upwind neighbours of the end faces lie outside the row
    detail::flux_span(D, row, 0, 1, true, false, 1 < lim);
    detail::flux_span(D, row, 1, iend - 1, true, true, true);
    detail::flux_span(D, row, std::max(iend - 1, 1), iend, true, true, false);
  } else {
    detail::flux_span(D, row, 0, iend, bias, k > 0, k + 1 < lim);
  }
}

void PotentialSolver::plane_fluxes(int k) {
  const Grid& g = g_;
  for (int j = -1; j < g.nj; ++j) {
    row_fluxes<0>(j, k);
    if (j < g.nj - 1) row_fluxes<1>(j, k);
    if (dims_ == 3 && k < g.nk - 1) row_fluxes<2>(j, k);
  }
}

namespace {

// Inputs of the mass balance of a run of nodes.
struct BalanceSpan {
  const double *rho, *div_frame, *vol, *mass_n, *mass_nm1;
  const double* flux[3];
  std::size_t stride[3];
  double dt;
  double* res;
};

// The balance of the nodes [n0, n1), all solved and off the wall: TL 0 steady, 2 backward Euler, 3
// BDF2; D the number of flux directions. The same operations in the same order as the general loop
// of plane_residual.
template <int TL, int D>
void balance_span(const BalanceSpan& b, std::size_t n0, std::size_t n1) {
  const double* __restrict rho = b.rho;
  const double* __restrict div = b.div_frame;
  double* __restrict res = b.res;
  for (std::size_t n = n0; n < n1; ++n) {
    double r = rho[n] * div[n];
    for (int d = 0; d < D; ++d) r += b.flux[d][n] - b.flux[d][n - b.stride[d]];
    if constexpr (TL != 0) {
      const double mass = rho[n] * b.vol[n];
      r += TL == 3 ? (3.0 * mass - 4.0 * b.mass_n[n] + b.mass_nm1[n]) / (2.0 * b.dt)
                   : (mass - b.mass_n[n]) / b.dt;
    }
    res[n] = r;
  }
}

template <int TL>
void balance_span_dims(const BalanceSpan& b, int dims, std::size_t n0, std::size_t n1) {
  if (dims == 3)
    balance_span<TL, 3>(b, n0, n1);
  else
    balance_span<TL, 2>(b, n0, n1);
}

}  // namespace

// Mass balance of the node n = (i, j, k) of any kind (the general case of plane_residual).
double PotentialSolver::node_balance(int i, int k, std::size_t n, bool steady, bool bdf2) const {
  const bool wall = kind_[n] == NodeKind::Wall;
  double r = rho_[n] * div_frame_[n];
  for (int d = 0; d < dims_; ++d) {
    const NodeArray& flux = scratch_flux_[d];
    // wall half cell: twice (upper face - wall face); the wall face carries the transpiration
    // mass flux rho (grad Phi - V_f - xdot) . S1 = -rho v_i . S1
    r += (d == 1 && wall) ? 2.0 * (flux[n] + rho_[n] * dot(induced_at(k), wall_face_area(i, k)))
                          : flux[n] - flux[n - stride_[d]];
  }
  if (!steady) {
    const double dt = opt_.dt, mass = rho_[n] * vol_[n];
    r += bdf2 ? (3.0 * mass - 4.0 * mass_n_[n] + mass_nm1_[n]) / (2.0 * dt) : (mass - mass_n_[n]) / dt;
  }
  return r;
}

// Mass balance of the solved nodes of plane k (unsteady: with the mass change), cut pairs averaged,
// and the row sums of the J-scaled residual for the norms. The rows strictly between the wall/cut row
// and the outer row of a solved plane hold only solved nodes inside their two far-field ends.
void PotentialSolver::plane_residual(int k, bool steady, RowNorms& rn) {
  const Grid& g = g_;
  const bool bdf2 = !steady && opt_.time_scheme == TimeScheme::BDF2 && have_nm1_;
  const int tl = steady ? 0 : bdf2 ? 3 : 2;
  const bool solved_plane = dims_ == 2 || (k > 0 && k < g.nk - 1);
  const BalanceSpan span{rho_.data(),
                         div_frame_.data(),
                         vol_.data(),
                         mass_n_.data(),
                         mass_nm1_.data(),
                         {scratch_flux_[0].data(), scratch_flux_[1].data(),
                          dims_ == 3 ? scratch_flux_[2].data() : scratch_flux_[0].data()},
                         {stride_[0], stride_[1], stride_[2]},
                         opt_.dt,
                         res_.data()};
  for (int j = 0; j < g.nj; ++j) {
    if (solved_plane && j > 0 && j < g.nj - 1) {
      const std::size_t n0 = g.idx(0, j, k), ni = static_cast<std::size_t>(g.ni);
      assert(kind_[n0] == NodeKind::Boundary && kind_[n0 + ni - 1] == NodeKind::Boundary);
      res_[n0] = res_[n0 + ni - 1] = 0;
      if (tl == 0) balance_span_dims<0>(span, dims_, n0 + 1, n0 + ni - 1);
      if (tl == 2) balance_span_dims<2>(span, dims_, n0 + 1, n0 + ni - 1);
      if (tl == 3) balance_span_dims<3>(span, dims_, n0 + 1, n0 + ni - 1);
      continue;
    }
    for (int i = 0; i < g.ni; ++i) {
      const std::size_t n = g.idx(i, j, k);
      res_[n] = kind_[n] == NodeKind::Boundary ? 0.0 : node_balance(i, k, n, steady, bdf2);
    }
  }
  if (dims_ == 3) average_cut_pair_residuals(k);
  for (int j = 0; j < g.nj; ++j) {
    double s = 0, mx = 0;
    int sup = 0, count = 0, imax = -1;
    for (int i = 0; i < g.ni; ++i) {
      const std::size_t n = g.idx(i, j, k);
      if (kind_[n] == NodeKind::Boundary) continue;
      const double rs = res_[n] / vol_geo_[kind_[n] == NodeKind::Fold ? g.idx(i, 1, k) : n];
      s += rs * rs;
      if (std::abs(rs) > mx || imax < 0) mx = std::abs(rs), imax = i;
      if (nu_[n] > 0) ++sup;
      ++count;
    }
    const std::size_t row = static_cast<std::size_t>(k) * g.nj + j;
    rn.sum[row] = s;
    rn.max[row] = mx;
    rn.supersonic[row] = sup;
    rn.count[row] = count;
    rn.imax[row] = imax;
  }
}

// Three passes over the k planes, each needing the previous one's results at the neighbouring planes:
// density (from the node differences), face fluxes, balances. Row sums are combined in a fixed order,
// so the norms do not depend on the thread count.
double PotentialSolver::evaluate_residual(bool steady, IterationRecord& rec) {
  ScopedTimer timer(times_.residual);
  const Grid& g = g_;
  compute_density(steady);
  const std::size_t N = g.size();
  for (int d = 0; d < dims_; ++d)
    if (scratch_flux_[d].size() != N) scratch_flux_[d].assign(N, 0.0);  // read entries are written first
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g.nk; ++k) plane_fluxes(k);
  RowNorms& rn = row_norms_;
  const std::size_t rows = static_cast<std::size_t>(g.nk) * g.nj;
  rn.sum.resize(rows);
  rn.max.resize(rows);
  rn.supersonic.resize(rows);
  rn.count.resize(rows);
  rn.imax.resize(rows);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g.nk; ++k) plane_residual(k, steady, rn);
  double s = 0, mx = 0;
  int sup = 0, count = 0;
  std::size_t worst = rows;
  for (std::size_t l = 0; l < rows; ++l) {
    s += rn.sum[l];
    if (rn.imax[l] >= 0 && (worst == rows || rn.max[l] > mx)) mx = rn.max[l], worst = l;
    sup += rn.supersonic[l];
    count += rn.count[l];
  }
  if (worst < rows) {
    rec.worst_i = rn.imax[worst];
    rec.worst_j = static_cast<int>(worst % static_cast<std::size_t>(g.nj));
    rec.worst_k = static_cast<int>(worst / static_cast<std::size_t>(g.nj));
  }
  rec.residual_l2 = std::sqrt(s / std::max(count, 1));
  rec.residual_max = mx;
  rec.supersonic_points = sup;
  last_res_ = rec.residual_l2;
  return rec.residual_l2;
}

// A cut point is stored twice (upper node i, lower node ni-1-i) with one unknown: the jump ties the two
// values. Each storage node balances a full cell with the differences of its own side; where the jump
// varies along the cut (spanwise at the tip: the trailed vortex sheet; chordwise in unsteady flow) the
// two balances differ and no single value zeroes both, so the sub-iterations stalled there (on the
// tip-station wake). The equation of the point is the mean of the two half-cell balances.
void PotentialSolver::average_cut_pair_residuals(int k) {
  const Grid& g = g_;
  for (int i = 0; i < g.ni / 2; ++i) {
    const int p = g.partner[i];
    if (p == i || g.jmin[g.sidx(i, k)] != JminType::Cut || !solved(i, 0, k) || !solved(p, 0, k)) continue;
    const std::size_t nu = g.idx(i, 0, k), nl = g.idx(p, 0, k);
    const double vu = vol_geo_[nu], vl = vol_geo_[nl];
    const double mean = 0.5 * (res_[nu] / vu + res_[nl] / vl);
    res_[nu] = mean * vu;
    res_[nl] = mean * vl;
  }
}

template <class Solver, class State, class F>
void PotentialSolver::each_level(Solver& self, State& s, F f) {
  f(self.phi_, s.phi), f(self.phi_n_, s.phi_n), f(self.mass_cur_, s.mass), f(self.mass_n_, s.mass_n);
  f(self.vol_, s.volume), f(self.vol_n_, s.volume_n), f(self.gamma_, s.gamma), f(self.gamma_n_, s.gamma_n);
}

SolverState PotentialSolver::state() const {
  SolverState s;
  s.time = time_;
  s.step = nstep_;
  s.have_previous = have_nm1_;
  s.grid_moved = grid_moving_;
  s.frame = frame_;
  s.induced = induced_;
  s.x = g_.x;
  s.xdot = g_.xdot;
  s.x_previous = x_nm1_;
  if (grid_moving_) s.x_level = x_n_;
  each_level(*this, s, [](const auto& mine, auto& saved) { saved = mine; });
  return s;
}

void PotentialSolver::restore(const SolverState& s) {
  const std::size_t n = g_.size();
  const bool fits = s.x.size() == n && s.xdot.size() == n && s.phi.size() == n && s.phi_n.size() == n &&
                    s.mass.size() == n && s.mass_n.size() == n && s.volume.size() == n &&
                    s.volume_n.size() == n && s.gamma.size() == gamma_.size() &&
                    s.gamma_n.size() == gamma_.size() && (s.x_previous.empty() || s.x_previous.size() == n) &&
                    (s.x_level.empty() || s.x_level.size() == n) &&
                    (s.induced.empty() || s.induced.size() == static_cast<std::size_t>(g_.nk));
  if (!fits)
    throw std::invalid_argument("PotentialSolver::restore: the state was saved on a grid of other sizes (" +
                                std::to_string(s.x.size()) + " nodes against " + std::to_string(n) + ")");
  g_.x = s.x;
  g_.xdot = s.xdot;
  x_n_ = s.x_level.empty() ? s.x : s.x_level;
  x_nm1_ = s.x_previous.empty() ? x_n_ : s.x_previous;
  x_levels_equal_ = false;  // shifted once more after the next step
  g_.update_ghost_coordinates();
  frame_ = s.frame;
  compute_metrics();
  compute_frame_terms();
  time_ = s.time;
  nstep_ = s.step;
  have_nm1_ = s.have_previous;
  grid_moving_ = s.grid_moved;
  induced_ = s.induced;
  each_level(*this, s, [](auto& mine, const auto& saved) { mine = saved; });
  // the levels before n are overwritten when the next step shifts the history
  phi_nm1_ = phi_n_, mass_nm1_ = mass_n_, vol_nm1_ = vol_n_, gamma_nm1_ = gamma_n_;
  compute_density(false, false);  // rho, a^2 and gradient of the state, as the step that made it left them
}

void PotentialSolver::set_induced_velocity(std::vector<Vec3> v) {
  if (!v.empty() && v.size() != static_cast<std::size_t>(g_.nk))
    throw std::invalid_argument("set_induced_velocity: one vector per spanwise station (" +
                                std::to_string(g_.nk) + ") or none");
  induced_ = std::move(v);
}

double PotentialSolver::evaluate_steady_residual() {
  IterationRecord rec;
  return evaluate_residual(true, rec);
}

double PotentialSolver::apply_update() {
  double dmax = 0;
#pragma omp parallel for schedule(static) reduction(max : dmax)
  for (std::size_t n = 0; n < g_.size(); ++n)
    if (kind_[n] != NodeKind::Boundary) {
      phi_[n] += dphi_[n];
      dmax = std::max(dmax, std::abs(dphi_[n]));
    }
  return dmax;
}

// Scratch of one implicit line: its nodes in line order (rev: the line runs against the index
// direction there) and the tridiagonal system.
struct PotentialSolver::SweepLine {
  explicit SweepLine(int cap) {
    nodes.reserve(cap);
    rev.reserve(cap);
  }
  void clear() {
    nodes.clear();
    rev.clear();
  }
  std::vector<std::size_t> nodes;
  std::vector<char> rev;
  std::vector<double> A, B, C, R;
};

// A wake/slit column whose j = 0 node is a solved cut point with a distinct partner.
bool PotentialSolver::cut_column(int i, int k) const {
  const Grid& g = g_;
  if (g.jmin[g.sidx(i, k)] != JminType::Cut) return false;
  const int p = g.partner[i];
  return p >= 0 && p != i && solved(i, 0, k) && solved(p, 0, k);
}

// Row of the factor in direction d for node (i,j,k), in index orientation: a couples to index - 1
// along d, c to index + 1. At a wall the reflected face; at a cut a is the face to the ghost.
void PotentialSolver::factor_row(int d, std::size_t n, double dtau, double& a, double& b, double& c) const {
  const std::size_t w = n - stride_[d];
  const NodeArray& add = d == 0 ? f_[0].a0 : d == 1 ? f_[1].a1 : f_[2].a2;
  const double sc = sweep_scale_[n];
  const double U = convection_scale_ * dtau * uc_[d][n];
  factor_coefficients(sc * rt_[d][w] * add[w], sc * rt_[d][n] * add[n], d == 1 && kind_[n] == NodeKind::Wall,
                      U, a, b, c);
}

// The row of far-field node b at an end of a line whose next node inward is c: delta_b - w delta_c =
// defect, when c is b's characteristic partner (else b keeps its identity row).
void PotentialSolver::far_field_end_row(const SweepBoundary& bnd, std::size_t b, std::size_t c, double& rhs,
                                        double& off_diagonal) {
  if (bnd.part[b] != c) return;
  rhs = bnd.defect[b];
  off_diagonal = -bnd.weight[b];
}

// Tridiagonal system of the line L (right-hand side from rhs_). Unsolved nodes are identity rows,
// far-field nodes their implicit boundary row; a cut row's ghost coupling is left out (lagged).
void PotentialSolver::assemble_line(int d, double dtau, const SweepBoundary& bnd, SweepLine& L) const {
  const int len = static_cast<int>(L.nodes.size());
  L.A.resize(len);
  L.B.resize(len);
  L.C.resize(len);
  L.R.resize(len);
  for (int m = 0; m < len; ++m) {
    const std::size_t n = L.nodes[m];
    L.R[m] = rhs_[n];
    const NodeKind kn = kind_[n];
    if (kn == NodeKind::Boundary || kn == NodeKind::Fold) {
      L.A[m] = 0.0;
      L.B[m] = 1.0;
      L.C[m] = 0.0;
      if (m == 0 && len > 1)
        far_field_end_row(bnd, n, L.nodes[1], L.R[m], L.C[m]);
      else if (m == len - 1 && len > 1)
        far_field_end_row(bnd, n, L.nodes[m - 1], L.R[m], L.A[m]);
      continue;
    }
    double a, b, c;
    factor_row(d, n, dtau, a, b, c);
    if (d == 1 && kn == NodeKind::Cut) a = 0.0;
    L.A[m] = L.rev[m] ? c : a;
    L.B[m] = b;
    L.C[m] = L.rev[m] ? a : c;
  }
}

void PotentialSolver::solve_line(SweepLine& L) {
  thomas(L.A, L.B, L.C, L.R, static_cast<int>(L.nodes.size()));
  for (std::size_t m = 0; m < L.nodes.size(); ++m) rhs_[L.nodes[m]] = L.R[m];
}

// One eta line through a wake or slit cut: the lower column from its outer end to j = 1, the cut point,
// the upper column to its outer end. The cut point's row is the mean of its two storage nodes' rows
// (the equation of average_cut_pair_residuals), so the coupling across the cut is implicit
// (SolverOptions::implicit_cut).
void PotentialSolver::sweep_through_cut(int i, int k, double dtau, const SweepBoundary& bnd, SweepLine& L) {
  const Grid& g = g_;
  const int p = g.partner[i], nj = g.nj, mc = nj - 1;
  L.clear();
  for (int j = nj - 1; j >= 1; --j) {
    L.nodes.push_back(g.idx(p, j, k));
    L.rev.push_back(1);
  }
  L.nodes.push_back(g.idx(i, 0, k));
  L.rev.push_back(0);
  for (int j = 1; j < nj; ++j) {
    L.nodes.push_back(g.idx(i, j, k));
    L.rev.push_back(0);
  }
  assemble_line(1, dtau, bnd, L);
  double au, bu, cu, al, bl, cl;
  factor_row(1, g.idx(i, 0, k), dtau, au, bu, cu);  // au: ghost side (lower column), cu: upper column
  factor_row(1, g.idx(p, 0, k), dtau, al, bl, cl);  // al: ghost side (upper column), cl: lower column
  L.A[mc] = 0.5 * (au + cl);
  L.B[mc] = 0.5 * (bu + bl);
  L.C[mc] = 0.5 * (cu + al);
  L.R[mc] = 0.5 * (rhs_[g.idx(i, 0, k)] + rhs_[g.idx(p, 0, k)]);
  solve_line(L);
  rhs_[g.idx(p, 0, k)] = L.R[mc];
}

void PotentialSolver::factor_and_solve(double dtau, bool steady) {
  ScopedTimer timer(times_.sweeps);
  ++times_.sweeps_calls;
  const Grid& g = g_;
  const double dt2 = dtau * dtau;
  convection_scale_ = !opt_.af_convection ? 0.0 : steady ? 1.0 : 2.0;  // see SolverOptions::af_convection
  // Far-field rows are implicit in the sweep of their own direction: delta_b - w delta_c = defect_b
  // (w = sensitivity of the characteristic value to the inward neighbour). Lagging them (Dirichlet
  // in the sweep, reset afterwards) made the row next to the outer boundary the worst residual and
  // stalled the sub-iterations at rotor time steps.
  NodeArray& bw = sweep_bw_;
  NodeArray& bdef = sweep_bdef_;
  std::vector<std::size_t>& bpart = sweep_bpart_;
  if (bpart.size() != g.size()) {
    bw.assign(g.size(), 0.0);
    bdef.assign(g.size(), 0.0);
    bpart.assign(g.size(), static_cast<std::size_t>(-1));
  }
  if (opt_.far_field != FarFieldType::Fixed) {
#pragma omp parallel for schedule(static)
    for (std::size_t p = 0; p < ff_pairs_.size(); ++p) {  // each boundary node appears once
      const auto [b, c] = ff_pairs_[p];
      bpart[b] = c;
      const FarFieldRow row = far_field_row(p, steady);
      bw[b] = row.weight;
      bdef[b] = row.value - phi_[b];
    }
  }
  // right-hand side
#pragma omp parallel for schedule(static)
  for (std::size_t n = 0; n < g.size(); ++n) {
    const bool unknown = kind_[n] != NodeKind::Boundary && kind_[n] != NodeKind::Fold;
    sweep_scale_[n] = unknown ? dt2 * a2_[n] / (rho_[n] * vol_[n]) : 0.0;
    rhs_[n] = sweep_scale_[n] * res_[n];
  }
  const SweepBoundary bnd{bw, bdef, bpart};
  const std::size_t block = static_cast<std::size_t>(2 * g.nj + g.ni - 2);  // far_field_pairs() of a plane
  fa_.resize(g.size());
  fb_.resize(g.size());
  fc_.resize(g.size());
  for (int d = 0; d < dims_; ++d) {
    if (d < 2 && !(d == 1 && opt_.implicit_cut)) {
      // xi and eta lines lie in a k plane: assemble and solve it while its rows are in cache
#pragma omp parallel for schedule(static)
      for (int k = 0; k < g.nk; ++k) {
        assemble_plane(d, k, dtau);
        far_field_factor_rows(d, k * block, (k + 1) * block, bnd);
        solve_plane(d, k);
      }
      continue;
    }
    if (d == 2) {
      solve_zeta_lines(dtau, bnd, block * g.nk);
      continue;
    }
    assemble_factor(d, dtau, bnd);
    solve_eta_lines_through_cuts(dtau, bnd);
  }
  dphi_.swap(rhs_);  // rhs_ is rebuilt from the residual by the next call
  relax_fold_nodes();
}

// Factor coefficients of direction d at every swept node (fa_ to index - 1, fb_ diagonal, fc_ to index
// + 1); unknown-free rows are identities, and far-field rows at the ends of a d-line are implicit with
// their inward neighbour along that line (the right-hand side is then their defect).
void PotentialSolver::assemble_factor(int d, double dtau, const SweepBoundary& bnd) {
  fa_.resize(g_.size());
  fb_.resize(g_.size());
  fc_.resize(g_.size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g_.nk; ++k) assemble_plane(d, k, dtau);
  const std::size_t chunk = 1024, pairs = ff_pairs_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < pairs; p += chunk) far_field_factor_rows(d, p, std::min(pairs, p + chunk), bnd);
}

// The rows of plane k (fa_, fb_, fc_ sized by the caller).
void PotentialSolver::assemble_plane(int d, int k, double dtau) {
  const std::size_t n0 = g_.idx(0, 0, k);
  assemble_nodes(d, n0, n0 + stride_[2] - stride_[1], dtau);
}

// The rows of the nodes [n0, n1) (fa_, fb_, fc_ sized by the caller).
void PotentialSolver::assemble_nodes(int d, std::size_t n0, std::size_t n1, double dtau) {
  const std::size_t s = stride_[d];
  const double* add = (d == 0 ? f_[0].a0 : d == 1 ? f_[1].a1 : f_[2].a2).data();
  const double *rt = rt_[d].data(), *uc = uc_[d].data(), *sc = sweep_scale_.data();
  const NodeKind* kind = kind_.data();
  const double cu = convection_scale_ * dtau;
  for (std::size_t n = n0; n < n1;) {
    const NodeKind kn = kind[n];
    if (kn == NodeKind::Solved) {  // a run of plain rows (most of the grid): one branch-free loop
      std::size_t end = n + 1;
      while (end < n1 && kind[end] == NodeKind::Solved) ++end;
      solved_factor_rows(n, end, s, add, rt, uc, sc, cu);
      n = end;
      continue;
    }
    if (kn == NodeKind::Boundary || kn == NodeKind::Fold) {
      fa_[n] = 0.0;
      fb_[n] = 1.0;
      fc_[n] = 0.0;
    } else {
      factor_coefficients(sc[n] * rt[n - s] * add[n - s], sc[n] * rt[n] * add[n],
                          d == 1 && kn == NodeKind::Wall, cu * uc[n], fa_[n], fb_[n], fc_[n]);
      if (d == 1 && kn == NodeKind::Cut) fa_[n] = 0.0;  // the ghost side of a cut is lagged
    }
    ++n;
  }
}

// factor_coefficients of the solved nodes [n0, n1) (no wall, cut or identity rows), with the upwind
// split of U as max(U, 0) and min(U, 0): the same values (x + 0 and x - 0 are x), without a branch.
void PotentialSolver::solved_factor_rows(std::size_t n0, std::size_t n1, std::size_t s, const double* add,
                                         const double* rt, const double* uc, const double* sc, double cu) {
  double* __restrict a = fa_.data();
  double* __restrict b = fb_.data();
  double* __restrict c = fc_.data();
  for (std::size_t n = n0; n < n1; ++n) {
    const double cm = sc[n] * rt[n - s] * add[n - s], cp = sc[n] * rt[n] * add[n], U = cu * uc[n];
    const double up = U > 0 ? U : 0.0, um = U > 0 ? 0.0 : U;
    a[n] = -cm - up;
    b[n] = 1.0 + cm + cp + up - um;
    c[n] = -cp + um;
  }
}

// Far-field rows at the ends of the d-lines among ff_pairs_[p0, p1): implicit with their inward
// neighbour (each boundary node appears once, so the pairs are independent).
void PotentialSolver::far_field_factor_rows(int d, std::size_t p0, std::size_t p1, const SweepBoundary& bnd) {
  const Grid& g = g_;
  const std::size_t s = stride_[d];
  const int last = d == 0 ? g.ni - 1 : d == 1 ? g.nj - 1 : g.nk - 1;
  for (std::size_t p = p0; p < p1; ++p) {
    const std::size_t b = ff_pairs_[p].first, c = bnd.part[b];
    if (c == static_cast<std::size_t>(-1)) continue;  // far field Fixed: Dirichlet rows
    const int i = static_cast<int>(b % g.ni), j = static_cast<int>((b / g.ni) % (g.nj + 1)) - 1;
    const int at = d == 0 ? i : d == 1 ? j : static_cast<int>(b / stride_[2]);
    if (at == 0)
      far_field_end_row(bnd, b, b + s, rhs_[b], fc_[b]);
    else if (at == last)
      far_field_end_row(bnd, b, b - s, rhs_[b], fa_[b]);
  }
}

// Thomas algorithm on `count` lines at once: line l has the nodes base + l * lstep + m * s, m < len.
// Running the lines side by side hides the division latency of the recursion (and vectorises where
// lstep = 1); the operations of each line are those of thomas(), so results are bitwise the same.
void PotentialSolver::thomas_lines(std::size_t base, int count, std::size_t lstep, std::size_t s, int len) {
  double* __restrict A = fa_.data();
  double* __restrict B = fb_.data();
  double* __restrict C = fc_.data();
  double* __restrict R = rhs_.data();
  for (int m = 1; m < len; ++m) {
    const std::size_t row = base + m * s;
    for (int l = 0; l < count; ++l) {
      const std::size_t n = row + l * lstep, p = n - s;
      const double w = A[n] / B[p];
      B[n] -= w * C[p];
      R[n] -= w * R[p];
    }
  }
  const std::size_t top = base + (len - 1) * s;
  for (int l = 0; l < count; ++l) R[top + l * lstep] /= B[top + l * lstep];
  for (int m = len - 2; m >= 0; --m) {
    const std::size_t row = base + m * s;
    for (int l = 0; l < count; ++l) {
      const std::size_t n = row + l * lstep;
      R[n] = (R[n] - C[n] * R[n + s]) / B[n];
    }
  }
}

// Every xi or eta line of the swept nodes (j >= 0), one k plane per task (zeta lines:
// solve_zeta_lines).
void PotentialSolver::solve_lines(int d) {
  assert(d < 2);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g_.nk; ++k) solve_plane(d, k);
}

void PotentialSolver::solve_plane(int d, int k) {
  const Grid& g = g_;
  if (d == 1)
    thomas_lines(g.idx(0, 0, k), g.ni, 1, stride_[1], g.nj);
  else
    thomas_lines(g.idx(0, 0, k), g.nj, stride_[1], 1, g.ni);
}

// Zeta factors assembled and solved per task (half an i row of one j, all k; nj alone splits unevenly
// over two threads), so each task's rows are still in cache; the root and outer far-field rows of its columns
// are the pairs after the plane blocks (planes pairs), listed by j, then i in [1, ni - 1), two per column.
void PotentialSolver::solve_zeta_lines(double dtau, const SweepBoundary& bnd, std::size_t planes) {
  const Grid& g = g_;
  const int half = g.ni / 2;
#pragma omp parallel for schedule(static)
  for (int t = 0; t < 2 * g.nj; ++t) {
    const int j = t / 2, i0 = t % 2 == 0 ? 0 : half, i1 = t % 2 == 0 ? half : g.ni;
    for (int k = 0; k < g.nk; ++k) assemble_nodes(2, g.idx(i0, j, k), g.idx(i0, j, k) + (i1 - i0), dtau);
    const int a = std::max(i0, 1), b = std::min(i1, g.ni - 1);
    if (j < g.nj - 1 && b > a) {
      const std::size_t row = planes + 2 * static_cast<std::size_t>(j) * (g.ni - 2);
      far_field_factor_rows(2, row + 2 * (a - 1), row + 2 * (b - 1), bnd);
    }
    thomas_lines(g.idx(i0, j, 0), i1 - i0, 1, stride_[2], g.nk);
  }
}

// SolverOptions::implicit_cut: the eta lines of the cut columns run through the cut (sweep_through_cut
// on their original right-hand sides); all other columns as in solve_lines.
void PotentialSolver::solve_eta_lines_through_cuts(double dtau, const SweepBoundary& bnd) {
  const Grid& g = g_;
  std::vector<std::pair<int, int>> cols;
  for (int k = 0; k < g.nk; ++k)
    for (int i = 0; i < g.ni / 2; ++i)
      if (cut_column(i, k)) cols.emplace_back(i, k);
  std::vector<double> keep;
  for (const auto& [i, k] : cols)
    for (int j = 0; j < g.nj; ++j) {
      keep.push_back(rhs_[g.idx(i, j, k)]);
      keep.push_back(rhs_[g.idx(g.partner[i], j, k)]);
    }
  solve_lines(1);
  std::size_t q = 0;
  for (const auto& [i, k] : cols)
    for (int j = 0; j < g.nj; ++j) {
      rhs_[g.idx(i, j, k)] = keep[q++];
      rhs_[g.idx(g.partner[i], j, k)] = keep[q++];
    }
#pragma omp parallel
  {
    SweepLine L(2 * g.nj);
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < cols.size(); ++c)
      sweep_through_cut(cols[c].first, cols[c].second, dtau, bnd, L);
  }
}

// Newton update of the fold's flux balance with its neighbours held (after the sweeps): dR/dPhi_f is
// minus the sum of its faces' coefficients rho~ A_dd (the eta face twice: its ghost mirrors the node
// ahead). Taking the fold into the xi sweep instead (implicit along the slit) converged more slowly.
void PotentialSolver::relax_fold_nodes() {
  const Grid& g = g_;
  if (dims_ != 3) return;
  const int i = g.ni / 2;
  for (int k = 1; k < g.nk - 1; ++k) {
    if (!is_fold(i, 0, k)) continue;
    const std::size_t n = g.idx(i, 0, k), w = g.idx(i - 1, 0, k), s = g.idx(i, 0, k - 1);
    const double diag = rt_[0][n] * f_[0].a0[n] + rt_[0][w] * f_[0].a0[w] + 2.0 * rt_[1][n] * f_[1].a1[n] +
                        rt_[2][n] * f_[2].a2[n] + rt_[2][s] * f_[2].a2[s];
    dphi_[n] = diag > 0 ? res_[n] / diag : 0.0;
  }
}

// kutta: update the circulation (Kutta condition and its convection along the wake) before the cut
// jumps are enforced; false holds it (the sub-iterations of a time step).
void PotentialSolver::project(bool steady, bool kutta) {
  ScopedTimer timer(times_.boundary);
  apply_boundary_conditions(steady);
  if (kutta) update_circulation(steady);
  enforce_cut_jumps();
  update_ghost_phi();
}

SolveStatus PotentialSolver::check_and_restore(const NodeArray& backup, double res0, double res) {
  bool finite = std::isfinite(res);
  if (finite) {
    const double* phi = phi_.data();
#pragma omp parallel for schedule(static) reduction(&& : finite)
    for (std::size_t n = 0; n < phi_.size(); ++n) finite = finite && std::isfinite(phi[n]);
  }
  if (!finite || res > opt_.divergence_limit * std::max(res0, 1e-300)) {
    phi_ = backup;
    update_ghost_phi();
    return finite ? SolveStatus::Diverged : SolveStatus::NonFinite;
  }
  return SolveStatus::Ok;
}

SolveStatus PotentialSolver::check_final_update(const NodeArray& backup, double dphi_first,
                                                double dphi_last) {
  bool finite = std::isfinite(dphi_last);
  if (finite) {
    const double *phi = phi_.data(), *rho = rho_.data();
#pragma omp parallel for schedule(static) reduction(&& : finite)
    for (std::size_t n = 0; n < phi_.size(); ++n)
      finite = finite && std::isfinite(phi[n]) && std::isfinite(rho[n]);
  }
  if (!finite || dphi_last > opt_.divergence_limit * std::max(dphi_first, 1e-300)) {
    phi_ = backup;
    update_ghost_phi();
    return finite ? SolveStatus::Diverged : SolveStatus::NonFinite;
  }
  return SolveStatus::Ok;
}

SolveStatus PotentialSolver::solve_steady(int max_iterations, double tolerance,
                                          std::vector<IterationRecord>* history) {
  if (opt_.steady_method == SteadyMethod::Newton && dims_ == 2)
    return solve_steady_newton(max_iterations, tolerance, history);
  const NodeArray backup = phi_;
  double res0 = -1;
  IterationRecord rec;
  for (int it = 0; it < max_iterations; ++it) {
    rec = IterationRecord{};
    rec.step = nstep_;
    rec.iteration = it;
    const double r = evaluate_residual(true, rec);
    if (res0 < 0) res0 = std::max(r, 1e-300);
    const SolveStatus st = check_and_restore(backup, res0, r);
    if (st != SolveStatus::Ok) return st;
    if (r <= tolerance * res0 || r < 1e-14) {
      if (history) history->push_back(rec);
      return SolveStatus::Ok;
    }
    const int m = it % opt_.steady_cycle;
    const double dtau = opt_.steady_cycle == 1
                            ? opt_.steady_dt_max
                            : opt_.steady_dt_min * std::pow(opt_.steady_dt_max / opt_.steady_dt_min,
                                                            static_cast<double>(m) / (opt_.steady_cycle - 1));
    factor_and_solve(dtau, true);
    rec.dphi_max = apply_update();
    if (history) history->push_back(rec);
    project(true);
  }
  rec = IterationRecord{};
  const double r = evaluate_residual(true, rec);
  const SolveStatus st = check_and_restore(backup, res0, r);
  if (st != SolveStatus::Ok) return st;
  finish_steady();
  return r <= tolerance * res0 ? SolveStatus::Ok : SolveStatus::NotConverged;
}

// A converged steady state becomes the time levels n and n-1 of a following unsteady run.
void PotentialSolver::finish_steady() {
  mass_cur_.assign(g_.size(), 0.0);
  for (std::size_t n = 0; n < g_.size(); ++n) mass_cur_[n] = rho_[n] * vol_[n];
  mass_n_ = mass_nm1_ = mass_cur_;
  phi_n_ = phi_nm1_ = phi_;
  gamma_n_ = gamma_nm1_ = gamma_;
}

SolveStatus PotentialSolver::step(std::vector<IterationRecord>* history) {
  const bool bdf2 = opt_.time_scheme == TimeScheme::BDF2 && have_nm1_;
  const double dt = opt_.dt;
  dtau_eff_ = bdf2 ? dt / 1.5 : dt;
  // shift the time levels; vol_ and mass_cur_ are rebuilt below and at the end of the step
  vol_nm1_.swap(vol_n_);
  vol_n_.swap(vol_);
  phi_nm1_.swap(phi_n_);
  phi_n_ = phi_;
  mass_nm1_.swap(mass_n_);
  mass_n_.swap(mass_cur_);
  gamma_nm1_ = gamma_n_;
  gamma_n_ = gamma_;
  if (!grid_moving_) {
    // static grid: no grid velocity from a previous move
    bool any = false;
    for (const Vec3& v : g_.xdot)
      if (v.x != 0 || v.y != 0 || v.z != 0) {
        any = true;
        break;
      }
    if (any) {
      std::fill(g_.xdot.begin(), g_.xdot.end(), Vec3{});
      compute_frame_terms();
    }
  }
#pragma omp parallel for schedule(static)
  for (std::size_t n = 0; n < g_.size(); ++n)
    vol_[n] = bdf2 ? (4.0 * vol_n_[n] - vol_nm1_[n] + 2.0 * dt * div_grid_[n]) / 3.0
                   : vol_n_[n] + dt * div_grid_[n];
  const bool moved = grid_moving_;
  grid_moving_ = false;
  const NodeArray& backup = phi_n_;  // the level-n state restored when a sub-iteration fails
  double res0 = -1;
  SolveStatus status = SolveStatus::Ok;
  // Sub-iterations: the AF sweep followed by the boundary/cut/Kutta projection is a fixed-point map
  // x -> G(x). Plain iteration x <- G(x) stalls or diverges at rotor time steps on stretched airfoil
  // grids (explicit Gamma, lagged cut partner and explicit cross terms are modes with |amplification|
  // near or above 1). Anderson acceleration (type II, depth m) mixes the last m iterates; for a linear
  // map it is equivalent to GMRES on (I - G') with the AF operator as preconditioner, which treats
  // the Gamma and cut coupling implicitly in the Krylov sense.
  if (aa_.depth() != std::max(opt_.anderson_depth, 0)) aa_ = AndersonMixer(opt_.anderson_depth);
  aa_.reset();
  AndersonMixer& aa = aa_;
  const bool use_newton = dims_ == 2 && opt_.step_method == StepMethod::Newton;
  bool not_converged = false;
  if (use_newton) {
    status = newton_solve(false, opt_.newton_iterations, opt_.newton_drop, history);
    if (status == SolveStatus::NotConverged) {
      not_converged = true;
      status = SolveStatus::Ok;
    }
  }
  bool evaluated = false;  // stopped on the residual drop: the density is that of the last evaluation
  double dphi_first = -1, dphi_last = 0;
  for (int p = 0; !use_newton && p < opt_.newton_iterations; ++p) {
    IterationRecord rec;
    rec.step = nstep_ + 1;
    rec.iteration = p;
    const double r = evaluate_residual(false, rec);
    if (res0 < 0) res0 = std::max(r, 1e-300);
    const SolveStatus st = check_and_restore(backup, res0, r);
    if (st != SolveStatus::Ok) {
      status = st;
      break;
    }
    if (p > 0 && r <= opt_.newton_drop * res0) {
      if (history) history->push_back(rec);
      evaluated = true;
      break;
    }
    copy_parallel(phi_, step_x_);
    const NodeArray& x = step_x_;
    factor_and_solve(dtau_eff_, false);
    rec.dphi_max = apply_update();
    dphi_last = rec.dphi_max;
    if (dphi_first < 0) dphi_first = std::max(dphi_last, 1e-300);
    if (history) history->push_back(rec);
    const bool kutta = opt_.kutta_update == KuttaUpdate::EverySweep;  // else held (SolverOptions)
    project(false, kutta);
    // The step ends on a plain sweep: a mixed iterate is an extrapolation that only a further sweep
    // checks. (Mixing the last of two sub-iterations amplified the 35/rev circulation mode of the tiny
    // forward case at 0.6 deg: periodicity 0.24 against 0.08 unmixed.)
    if (p + 1 < opt_.newton_iterations && aa.mix(x, phi_)) project(false, kutta);
  }
  if (status == SolveStatus::Ok && !use_newton) {
    const bool held = opt_.kutta_update == KuttaUpdate::OncePerStep;
    if (held) project(false);  // Gamma^{n+1} (Kutta and wake convection) and the cut jumps it sets
    // The final state needs its density (for the mass term of the next step) but not its flux
    // balance, switch or contravariant velocities: the next step evaluates those on the moved grid
    // anyway. A growing correction stands in for a growing residual.
    if (held || !evaluated) {
      ScopedTimer timer(times_.residual);
      compute_density(false, false);
    }
    if (!evaluated) status = check_final_update(backup, dphi_first, dphi_last);
  }
  if (status != SolveStatus::Ok) {
    // roll the time levels back so the caller can retry with a smaller step
    phi_ = phi_n_;
    phi_n_ = phi_nm1_;
    mass_cur_ = mass_n_;
    mass_n_ = mass_nm1_;
    vol_ = vol_n_;
    vol_n_ = vol_nm1_;
    gamma_ = gamma_n_;
    gamma_n_ = gamma_nm1_;
    update_ghost_phi();
    return status;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t n = 0; n < g_.size(); ++n) mass_cur_[n] = rho_[n] * vol_[n];
  have_nm1_ = true;
  time_ += dt;
  ++nstep_;
  if (moved || !x_levels_equal_) {
    x_nm1_.swap(x_n_);
    x_n_ = g_.x;
    x_levels_equal_ = !moved;
  }
  ++times_.steps;
  return not_converged ? SolveStatus::NotConverged : SolveStatus::Ok;
}

}  // namespace rotor::flow
