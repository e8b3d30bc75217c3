#include "rotor/coupling/motion_sampling.hpp"

#include <algorithm>
#include <cassert>

namespace rotor::coupling {
namespace {

// Cubic Hermite on [0, h] at t in [0, 1] from end values and end slopes (d/dr).
double hermite(double y0, double s0, double y1, double s1, double h, double t) {
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * h * s0 + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * h * s1;
}

// Its derivative d/dr.
double hermite_slope(double y0, double s0, double y1, double s1, double h, double t) {
  const double t2 = t * t;
  return ((6 * t2 - 6 * t) * y0 + (3 * t2 - 4 * t + 1) * h * s0 + (-6 * t2 + 6 * t) * y1 + (3 * t2 - 2 * t) * h * s1) / h;
}

}  // namespace

MotionSample sample_motion(const BladeMotion& m, double r) {
  assert(m.size() >= 2);
  MotionSample s;
  s.r = r;
  const double rq = std::clamp(r, m.r_m.front(), m.r_m.back());
  std::size_t i = std::upper_bound(m.r_m.begin(), m.r_m.end(), rq) - m.r_m.begin();
  i = std::clamp<std::size_t>(i, 1, m.size() - 1);
  const std::size_t a = i - 1, b = i;
  const double h = m.r_m[b] - m.r_m[a], t = (rq - m.r_m[a]) / h;
  auto lin = [&](const std::vector<double>& y) { return (1 - t) * y[a] + t * y[b]; };
  s.u = lin(m.u);
  s.twist = lin(m.rx);
  s.du = lin(m.du);
  s.dtwist = lin(m.drx);
  s.w = hermite(m.w[a], -m.ry[a], m.w[b], -m.ry[b], h, t);
  s.v = hermite(m.v[a], m.rz[a], m.v[b], m.rz[b], h, t);
  s.dw = hermite(m.dw[a], -m.dry[a], m.dw[b], -m.dry[b], h, t);
  s.dv = hermite(m.dv[a], m.drz[a], m.dv[b], m.drz[b], h, t);
  s.w_slope = hermite_slope(m.w[a], -m.ry[a], m.w[b], -m.ry[b], h, t);
  s.v_slope = hermite_slope(m.v[a], m.rz[a], m.v[b], m.rz[b], h, t);
  return s;
}

}  // namespace rotor::coupling
