#include "row_kernels.hpp"

#include <cmath>
#include <limits>

#include "clones.hpp"

namespace rotor::flow::detail {

namespace {

// One pass over the row: the density pass is memory-bound (some thirty doubles per node), so the
// gradient is not stored and re-read, and the area vectors are read once. TL: time levels of Phi_t
// (0 steady, 2 backward Euler, 3 BDF2); GRAD: compute the gradient from the differences (else take
// r.grad); RES: also M^2 and the contravariant velocities (DensityParams::residual_inputs); MOVING:
// read the grid velocities (else they are all zero: DensityParams::grid_at_rest, the same results). The
// arithmetic follows the Vec3 operators it replaced.
template <int TL, bool GRAD, bool RES, bool MOVING>
[[gnu::always_inline]] inline void density_loop(const DensityRow& r, std::size_t count,
                                                const DensityParams& p) {
  const double* __restrict d0 = r.d0, * __restrict d1 = r.d1, * __restrict d2 = r.d2;
  const Vec3* __restrict vf = r.vf, * __restrict xd = r.xdot;
  const Vec3* __restrict s0 = r.s0, * __restrict s1 = r.s1, * __restrict s2 = r.s2;
  const double* __restrict phi = r.phi, * __restrict pn = r.phi_n, * __restrict pnm1 = r.phi_nm1;
  const double* __restrict vol = r.vol;
  Vec3* __restrict grad = r.grad;
  double* __restrict a2 = r.a2, * __restrict rho = r.rho, * __restrict m2 = r.m2;
  double* __restrict uc0 = r.uc0, * __restrict uc1 = r.uc1, * __restrict uc2 = r.uc2;
  const double dt = p.dt, gm1 = p.gm1, floor = p.arg_floor, span = p.span ? 1.0 : 0.0;
#pragma omp simd
  for (std::size_t i = 0; i < count; ++i) {
    const double iv = 1.0 / vol[i];
    double gx, gy, gz;
    if constexpr (GRAD) {
      gx = iv * (d0[i] * s0[i].x + d1[i] * s1[i].x + d2[i] * s2[i].x);
      gy = iv * (d0[i] * s0[i].y + d1[i] * s1[i].y + d2[i] * s2[i].y);
      gz = iv * (d0[i] * s0[i].z + d1[i] * s1[i].z + d2[i] * s2[i].z);
      grad[i].x = gx, grad[i].y = gy, grad[i].z = gz;
    } else {
      gx = grad[i].x, gy = grad[i].y, gz = grad[i].z;
    }
    const double qx = gx - vf[i].x, qy = gy - vf[i].y, qz = gz - vf[i].z;
    double pt = 0.0;
    if constexpr (TL == 3) pt = (3.0 * phi[i] - 4.0 * pn[i] + pnm1[i]) / (2.0 * dt);
    if constexpr (TL == 2) pt = (phi[i] - pn[i]) / dt;
    if constexpr (TL != 0 && MOVING) pt -= xd[i].x * gx + xd[i].y * gy + xd[i].z * gz;
    const double q2 = qx * qx + qy * qy + qz * qz;
    const double v2 = vf[i].x * vf[i].x + vf[i].y * vf[i].y + vf[i].z * vf[i].z;
    const double b = 1.0 - gm1 * (pt + 0.5 * q2 - 0.5 * v2);
    const double arg = floor < b ? b : floor;  // std::max(floor, b), which GCC vectorises; std::fmax not
    a2[i] = arg;
    rho[i] = arg * arg * std::sqrt(arg);  // arg^(1/(gamma-1)) = arg^2.5
    if constexpr (RES) {
      // type of the equation in the moving coordinates: the velocity relative to the grid
      const double rx = MOVING ? qx - xd[i].x : qx, ry = MOVING ? qy - xd[i].y : qy,
                   rz = MOVING ? qz - xd[i].z : qz;
      m2[i] = (rx * rx + ry * ry + rz * rz) / arg;
      uc0[i] = (s0[i].x * rx + s0[i].y * ry + s0[i].z * rz) * iv;
      uc1[i] = (s1[i].x * rx + s1[i].y * ry + s1[i].z * rz) * iv;
      uc2[i] = span * ((s2[i].x * rx + s2[i].y * ry + s2[i].z * rz) * iv);
    }
  }
}

template <bool GRAD, bool RES, bool MOVING>
[[gnu::always_inline]] inline void density_levels(const DensityRow& r, std::size_t count,
                                                  const DensityParams& p) {
  if (p.time_levels == 3)
    density_loop<3, GRAD, RES, MOVING>(r, count, p);
  else if (p.time_levels == 2)
    density_loop<2, GRAD, RES, MOVING>(r, count, p);
  else
    density_loop<0, GRAD, RES, MOVING>(r, count, p);
}

template <bool GRAD, bool RES>
[[gnu::always_inline]] inline void density_motion(const DensityRow& r, std::size_t count,
                                                  const DensityParams& p) {
  if (p.grid_at_rest)
    density_levels<GRAD, RES, false>(r, count, p);
  else
    density_levels<GRAD, RES, true>(r, count, p);
}

template <bool GRAD>
[[gnu::always_inline]] inline void density_dispatch(const DensityRow& r, std::size_t count,
                                                    const DensityParams& p) {
  if (p.residual_inputs)
    density_motion<GRAD, true>(r, count, p);
  else
    density_motion<GRAD, false>(r, count, p);
}

// Faces of one direction D over [begin, end); BIAS/LO/HI as flux_span (compile-time, so the loop has
// no branch and reads no neighbour it may not).
template <int D, bool BIAS, bool LO, bool HI>
[[gnu::always_inline]] inline void flux_loop(const FluxRow& r, int begin, int end) {
  const double* __restrict phi = r.phi, * __restrict rho = r.rho, * __restrict nu = r.nu;
  const double* __restrict d0 = r.d0, * __restrict d1 = r.d1, * __restrict d2 = r.d2;
  const double* __restrict a0 = r.a0, * __restrict a1 = r.a1, * __restrict a2 = r.a2, * __restrict w = r.w;
  double* __restrict rt = r.rt, * __restrict fl = r.fl;
  const std::ptrdiff_t s = r.s;
#pragma omp simd
  for (int i = begin; i < end; ++i) {
    const std::ptrdiff_t n = i, e = n + s;
    const double p0 = D == 0 ? phi[e] - phi[n] : 0.5 * (d0[n] + d0[e]);
    const double p1 = D == 1 ? phi[e] - phi[n] : 0.5 * (d1[n] + d1[e]);
    const double p2 = D == 2 ? phi[e] - phi[n] : 0.5 * (d2[n] + d2[e]);
    const double uf = a0[n] * p0 + a1[n] * p1 + a2[n] * p2 - w[n];
    double rf = 0.5 * (rho[n] + rho[e]);
    if constexpr (BIAS) {
      // nu = 0 makes the biased value the centred one exactly, so only the flow direction selects
      const double centred = rf;
      if constexpr (LO) {
        const double up = (1 - nu[n]) * centred + nu[n] * (0.5 * (rho[n - s] + rho[n]));
        rf = uf > 0 ? up : rf;
      }
      if constexpr (HI) {
        const double down = (1 - nu[e]) * centred + nu[e] * (0.5 * (rho[e] + rho[e + s]));
        rf = uf < 0 ? down : rf;
      }
    }
    rt[n] = rf;
    fl[n] = rf * uf;
  }
}

template <int D>
[[gnu::always_inline]] inline void flux_dispatch(const FluxRow& r, int begin, int end, bool bias, bool lo,
                                                 bool hi) {
  if (!bias) return flux_loop<D, false, false, false>(r, begin, end);
  if (lo && hi) return flux_loop<D, true, true, true>(r, begin, end);
  if (lo) return flux_loop<D, true, true, false>(r, begin, end);
  if (hi) return flux_loop<D, true, false, true>(r, begin, end);
  flux_loop<D, true, false, false>(r, begin, end);
}

template <int D, bool DUAL>
[[gnu::always_inline]] inline void face_metrics_loop(const FaceMetricsRow& r, int begin, int end) {
  const Vec3* __restrict x = r.x, * __restrict cc = r.cc;
  const Vec3* __restrict dx0 = r.dx0, * __restrict dx1 = r.dx1, * __restrict dx2 = r.dx2;
  Vec3* __restrict area = r.area;
  double* __restrict a0 = r.a0, * __restrict a1 = r.a1, * __restrict a2 = r.a2;
  const std::ptrdiff_t se = r.se, s1 = r.s1, s2 = r.s2;
#pragma omp simd
  for (int i = begin; i < end; ++i) {
    const std::ptrdiff_t n = i, e = n + se;
    // tangents: the difference across the face along D, face means of the node tangents otherwise
    const auto tangent = [&](const Vec3* __restrict t, bool across, int c) {
      return across ? (c == 0   ? x[e].x - x[n].x
                       : c == 1 ? x[e].y - x[n].y
                                : x[e].z - x[n].z)
                    : 0.5 * (c == 0   ? t[n].x + t[e].x
                             : c == 1 ? t[n].y + t[e].y
                                      : t[n].z + t[e].z);
    };
    const double t0x = tangent(dx0, D == 0, 0), t0y = tangent(dx0, D == 0, 1), t0z = tangent(dx0, D == 0, 2);
    const double t1x = tangent(dx1, D == 1, 0), t1y = tangent(dx1, D == 1, 1), t1z = tangent(dx1, D == 1, 2);
    const double t2x = tangent(dx2, D == 2, 0), t2y = tangent(dx2, D == 2, 1), t2z = tangent(dx2, D == 2, 2);
    const double s0x = t1y * t2z - t1z * t2y, s0y = t1z * t2x - t1x * t2z, s0z = t1x * t2y - t1y * t2x;
    const double s1x = t2y * t0z - t2z * t0y, s1y = t2z * t0x - t2x * t0z, s1z = t2x * t0y - t2y * t0x;
    const double s2x = t0y * t1z - t0z * t1y, s2y = t0z * t1x - t0x * t1z, s2z = t0x * t1y - t0y * t1x;
    const double v = t0x * s0x + t0y * s0y + t0z * s0z;
    // the spanwise faces along the tip-slit fold line have no area (and no volume): no flux
    const double iv = 1.0 / (v != 0.0 ? v : std::numeric_limits<double>::infinity());
    double ax = D == 0 ? s0x : D == 1 ? s1x : s2x;
    double ay = D == 0 ? s0y : D == 1 ? s1y : s2y;
    double az = D == 0 ? s0z : D == 1 ? s1z : s2z;
    if constexpr (DUAL) {
      const double px = cc[n].x - cc[n - s1 - s2].x, py = cc[n].y - cc[n - s1 - s2].y,
                   pz = cc[n].z - cc[n - s1 - s2].z;
      const double qx = cc[n - s1].x - cc[n - s2].x, qy = cc[n - s1].y - cc[n - s2].y,
                   qz = cc[n - s1].z - cc[n - s2].z;
      ax = 0.5 * (py * qz - pz * qy);
      ay = 0.5 * (pz * qx - px * qz);
      az = 0.5 * (px * qy - py * qx);
    }
    area[n].x = ax, area[n].y = ay, area[n].z = az;
    a0[n] = (ax * s0x + ay * s0y + az * s0z) * iv;
    a1[n] = (ax * s1x + ay * s1y + az * s1z) * iv;
    a2[n] = (ax * s2x + ay * s2y + az * s2z) * iv;
  }
}

template <int D>
[[gnu::always_inline]] inline void face_metrics_dispatch(const FaceMetricsRow& r, int begin, int end,
                                                         bool dual) {
  if (dual)
    face_metrics_loop<D, true>(r, begin, end);
  else
    face_metrics_loop<D, false>(r, begin, end);
}

// moved_row's loop in scalars: in an omp simd loop GCC keeps any local aggregate (a Vec3 or a plain
// struct of three doubles) in memory, one copy per lane, and the loop then does not vectorise. Each
// rotation by (s, cm) = (sin a, cos a - 1) about an axis turns e_b toward e_c (b, c the next two axes):
// (R - I) v = (cm v_b - s v_c) e_b + (s v_b + cm v_c) e_c, as grid_motion.hpp's kinematics.
[[gnu::always_inline]] inline void moved_loop(const MovedRow& r, std::size_t count, const MovedParams& p) {
  const Vec3* __restrict xr = r.x_ref;
  const double* __restrict f = r.f;
  const double* __restrict sx = r.s[0], * __restrict sv = r.s[1], * __restrict sw = r.s[2], * __restrict sf = r.s[3], * __restrict sl = r.s[4];
  const double* __restrict cx = r.cm1[0], * __restrict cv = r.cm1[1], * __restrict cw = r.cm1[2], * __restrict cf = r.cm1[3], * __restrict cl = r.cm1[4];
  Vec3* __restrict x = r.x;
  const double r0 = p.r, a0 = p.r - p.hinge_r, tu = p.trans.x, tv = p.trans.y, tw = p.trans.z;
#pragma omp simd
  for (std::size_t i = 0; i < count; ++i) {
    const double px = xr[i].x, py = xr[i].y, pz = xr[i].z;
    const double qx = px - r0, qy = py, qz = pz;
    // pitch about x: D_x q, u = R_x q
    const double dxy = cx[i] * qy - sx[i] * qz, dxz = sx[i] * qy + cx[i] * qz;
    const double ux = qx, uy = qy + dxy, uz = qz + dxz;
    // flap slope about y (angle -w'): D_y u, then lag slope about z (angle v') of u + D_y u
    const double dyz = cw[i] * uz - sw[i] * ux, dyx = sw[i] * uz + cw[i] * ux;
    const double vx = ux + dyx, vy = uy;  // its z component is not needed by the z rotation
    const double dzx = cv[i] * vx - sv[i] * vy, dzy = sv[i] * vx + cv[i] * vy;
    // (R_s R_x - I) q
    const double sec_x = dzx + dyx, sec_y = dzy + dxy, sec_z = dyz + dxz;
    const double tnx = f[i] * tu, tny = f[i] * tv, tnz = f[i] * tw;
    // arm about the hinge, lag about z, then flap about y (angle -beta)
    const double ax = a0 + tnx + qx + sec_x, ay = tny + qy + sec_y, az = tnz + qz + sec_z;
    const double lx = cl[i] * ax - sl[i] * ay, ly = sl[i] * ax + cl[i] * ay;
    const double bx = ax + lx, bz = az;
    const double hz = cf[i] * bz - sf[i] * bx, hx = sf[i] * bz + cf[i] * bx;
    x[i].x = px + (tnx + sec_x + (hx + lx));
    x[i].y = py + (tny + sec_y + ly);
    x[i].z = pz + (tnz + sec_z + hz);
  }
}

// node_metrics_span's loop, in scalars (see moved_loop).
[[gnu::always_inline]] inline void node_metrics_loop(const NodeMetricsRow& r, int begin, int end) {
  const double* __restrict x = &r.x->x;
  double* __restrict t0 = &r.dx0->x, * __restrict t1 = &r.dx1->x, * __restrict t2 = &r.dx2->x;
  double* __restrict s0 = &r.s0->x, * __restrict s1 = &r.s1->x, * __restrict s2 = &r.s2->x;
  double* __restrict vol = r.vol;
  const double a0 = r.l1.c0, a1 = r.l1.c1, a2 = r.l1.c2, b0 = r.l2.c0, b1 = r.l2.c1, b2 = r.l2.c2;
  const std::ptrdiff_t ao1 = 3 * r.l1.o1, ao2 = 3 * r.l1.o2, bo1 = 3 * r.l2.o1, bo2 = 3 * r.l2.o2;
#pragma omp simd
  for (int i = begin; i < end; ++i) {
    double e0[3], e1[3], e2[3];
    for (int c = 0; c < 3; ++c) {
      const std::ptrdiff_t n = 3 * static_cast<std::ptrdiff_t>(i) + c;
      e0[c] = (x[n + 3] - x[n - 3]) * 0.5;
      e1[c] = ((a0 * x[n] + a1 * x[n + ao1]) + a2 * x[n + ao2]) * 0.5;
      e2[c] = ((b0 * x[n] + b1 * x[n + bo1]) + b2 * x[n + bo2]) * 0.5;
    }
    const double m0[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                          e1[0] * e2[1] - e1[1] * e2[0]};
    const double m1[3] = {e2[1] * e0[2] - e2[2] * e0[1], e2[2] * e0[0] - e2[0] * e0[2],
                          e2[0] * e0[1] - e2[1] * e0[0]};
    const double m2[3] = {e0[1] * e1[2] - e0[2] * e1[1], e0[2] * e1[0] - e0[0] * e1[2],
                          e0[0] * e1[1] - e0[1] * e1[0]};
    for (int c = 0; c < 3; ++c) {
      const std::ptrdiff_t n = 3 * static_cast<std::ptrdiff_t>(i) + c;
      t0[n] = e0[c], t1[n] = e1[c], t2[n] = e2[c];
      s0[n] = m0[c], s1[n] = m1[c], s2[n] = m2[c];
    }
    vol[i] = e0[0] * m0[0] + e0[1] * m0[1] + e0[2] * m0[2];
  }
}

}  // namespace

// The kernels (clones.hpp). The loops above are always_inline: an out-of-line template instance would
// be compiled for the default target only.

ROTOR_CLONES void density_row(const DensityRow& r, std::size_t count, const DensityParams& p) {
  density_dispatch<true>(r, count, p);
}

ROTOR_CLONES void density_from_gradients(const DensityRow& r, std::size_t count, const DensityParams& p) {
  density_dispatch<false>(r, count, p);
}

ROTOR_CLONES void flux_span(int D, const FluxRow& r, int begin, int end, bool bias, bool lo, bool hi) {
  if (D == 0)
    flux_dispatch<0>(r, begin, end, bias, lo, hi);
  else if (D == 1)
    flux_dispatch<1>(r, begin, end, bias, lo, hi);
  else
    flux_dispatch<2>(r, begin, end, bias, lo, hi);
}

ROTOR_CLONES void face_metrics_span(int D, const FaceMetricsRow& r, int begin, int end, bool dual) {
  if (D == 0)
    face_metrics_dispatch<0>(r, begin, end, dual);
  else if (D == 1)
    face_metrics_dispatch<1>(r, begin, end, dual);
  else
    face_metrics_dispatch<2>(r, begin, end, dual);
}

ROTOR_CLONES void moved_row(const MovedRow& r, std::size_t count, const MovedParams& p) {
  moved_loop(r, count, p);
}

ROTOR_CLONES void node_metrics_span(const NodeMetricsRow& r, int begin, int end) {
  node_metrics_loop(r, begin, end);
}

}  // namespace rotor::flow::detail
