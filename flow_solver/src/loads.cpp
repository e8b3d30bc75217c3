#include "rotor/flow/loads.hpp"

#include <cmath>

namespace rotor::flow {
namespace {

struct SectionFrame {
  Vec3 le, te, chord_dir, normal_dir;
  double chord_len;
};

// The station's point on the undeformed pitch axis, where the onset flow and reference speed are taken.
Vec3 pitch_axis_point(const Grid& g, int k) { return g.two_d ? Vec3{} : g.station_r[k] * g.span_axis(); }

SectionFrame section_frame(const Grid& g, int k) {
  SectionFrame f;
  f.te = g.x[g.idx(g.i_te_upper(), 0, k)];
  // LE: wall node farthest from the TE
  double best = -1;
  for (int i = g.i_te_upper(); i <= g.i_te_lower(); ++i) {
    const double d = norm(g.x[g.idx(i, 0, k)] - f.te);
    if (d > best) {
      best = d;
      f.le = g.x[g.idx(i, 0, k)];
    }
  }
  f.chord_len = best;
  f.chord_dir = (1.0 / best) * (f.te - f.le);
  // the aft-pointing chord turned by +90 deg about the span axis, toward +z (toward (cz, -cy) in the
  // y-z plane of an unconed section)
  f.normal_dir = cross(f.chord_dir, g.span_axis());
  return f;
}

}  // namespace

double reference_mach(const PotentialSolver& s, const LoadOptions& o, int k) {
  const double local = norm(s.frame().at(pitch_axis_point(s.grid(), k)));
  switch (o.reference) {
    case CpReference::LocalSection:
      return local;
    case CpReference::FreeStream:
      return o.free_stream_nd > 0 ? o.free_stream_nd : (o.tip_speed_nd > 0 ? o.tip_speed_nd : local);
    case CpReference::Tip:
      return o.tip_speed_nd > 0 ? o.tip_speed_nd : local;
  }
  return local;
}

std::vector<SurfacePoint> surface_distribution(const PotentialSolver& s, const LoadOptions& o) {
  const Grid& g = s.grid();
  std::vector<SurfacePoint> out;
  for (int k = 0; k < g.nk; ++k) {
    if (!g.is_blade_station(k) || g.jmin[g.sidx(g.i_te_upper() + 1, k)] != JminType::Wall) continue;
    const SectionFrame f = section_frame(g, k);
    const double mr = reference_mach(s, o, k);
    for (int i = g.i_te_upper(); i <= g.i_te_lower(); ++i) {
      const std::size_t n = g.idx(i, 0, k);
      SurfacePoint p;
      p.station = k;
      p.r = g.station_r[k] * o.chord;
      p.x_over_c = dot(g.x[n] - f.le, f.chord_dir) / f.chord_len;
      p.surface = i < g.ni / 2 ? +1 : -1;
      p.cp = 2.0 / (kGamma * mr * mr) * (std::pow(s.density()[n], kGamma) - 1.0);
      p.mach = s.mach(n);
      p.i = i;
      out.push_back(p);
    }
  }
  return out;
}

std::vector<SectionLoads> section_loads(const PotentialSolver& s, const LoadOptions& o) {
  const Grid& g = s.grid();
  std::vector<SectionLoads> out;
  const double fscale = o.rho_inf * o.a_inf * o.a_inf * o.chord;  // nd force per span -> N/m
  for (int k = 0; k < g.nk; ++k) {
    if (!g.is_blade_station(k) || g.jmin[g.sidx(g.i_te_upper() + 1, k)] != JminType::Wall) continue;
    const SectionFrame f = section_frame(g, k);
    const Vec3 axis = f.le + (o.moment_axis_x_over_c * f.chord_len) * f.chord_dir;
    const Vec3 span = g.span_axis();
    Vec3 F{};
    double M = 0;
    for (int i = g.i_te_upper(); i < g.i_te_lower(); ++i) {
      const std::size_t a = g.idx(i, 0, k), b = g.idx(i + 1, 0, k);
      const double pa = (std::pow(s.density()[a], kGamma) - 1.0) / kGamma;
      const double pb = (std::pow(s.density()[b], kGamma) - 1.0) / kGamma;
      // outward normal times length for the traversal upper TE -> LE -> lower TE, in the section plane
      // ((-dz, dy) in the y-z plane of an unconed section)
      const Vec3 n = cross(span, g.x[b] - g.x[a]);
      const Vec3 df = (-0.5 * (pa + pb)) * n;
      F += df;
      M += dot(cross(0.5 * (g.x[a] + g.x[b]) - axis, df), span);
    }
    SectionLoads L;
    L.station = k;
    L.r = g.station_r[k] * o.chord;
    L.m_ref = reference_mach(s, o, k);
    const double q = 0.5 * L.m_ref * L.m_ref * f.chord_len;
    L.cn = dot(F, f.normal_dir) / q;
    L.cc = dot(F, f.chord_dir) / q;
    // lift and drag in the section plane: its axes y and up = span x y (z when unconed)
    const Vec3 up = cross(span, Vec3{0.0, 1.0, 0.0});
    const Vec3 onset = -s.frame().at(pitch_axis_point(g, k));
    const double oy = onset.y, oz = dot(onset, up), on = std::hypot(oy, oz);
    const double dy = on > 0 ? oy / on : f.chord_dir.y, dz = on > 0 ? oz / on : dot(f.chord_dir, up);
    const double Fy = F.y, Fz = dot(F, up);
    L.cd = (Fy * dy + Fz * dz) / q;
    L.cl = (Fy * dz - Fz * dy) / q;
    L.cm = M / (q * f.chord_len);
    L.force = fscale * F;
    L.moment = M * fscale * o.chord;
    out.push_back(L);
  }
  return out;
}

}  // namespace rotor::flow
