#include "rotor/flow/prescribed_wake.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rotor::flow {

Eigen::Vector3d segment_velocity(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p,
                                 double gamma, double core_radius) {
  const Eigen::Vector3d r0 = b - a, r1 = p - a, r2 = p - b;
  const Eigen::Vector3d c = r1.cross(r2);
  const double c2 = c.squaredNorm(), l2 = r0.squaredNorm();
  const double n1 = r1.norm(), n2 = r2.norm();
  // on the line (or a zero-length segment): no velocity, the limit of the cored kernel there
  if (l2 == 0.0 || n1 == 0.0 || n2 == 0.0 || c2 <= 1e-28 * l2 * std::max(n1 * n1, n2 * n2))
    return Eigen::Vector3d::Zero();
  const double h2 = c2 / l2;  // squared distance to the line
  const double rc2 = core_radius * core_radius;
  const double core = rc2 > 0 ? h2 / std::sqrt(rc2 * rc2 + h2 * h2) : 1.0;
  const double k = gamma / (4 * std::numbers::pi) * r0.dot(r1 / n1 - r2 / n2) / c2;
  return k * core * c;
}

double WakeCurve::at(double psi_w, bool extend) const {
  assert(age.size() >= 2 && age.size() == value.size());
  const auto hi = std::upper_bound(age.begin(), age.end(), psi_w);
  std::size_t k = static_cast<std::size_t>(hi - age.begin());
  if (k == age.size() && !extend) return value.back();
  k = std::clamp<std::size_t>(k, 1,
                              age.size() - 1);  // before age[0] or past the end: the end interval's line
  const double w = (psi_w - age[k - 1]) / (age[k] - age[k - 1]);
  return value[k - 1] + w * (value[k] - value[k - 1]);
}

double HoverWakeGeometry::radius(double psi_w) const {
  if (!radius_table.empty()) return radius_table.at(psi_w, false);
  return A + (1 - A) * std::exp(-Lambda * psi_w);
}

double HoverWakeGeometry::z(double psi_w) const {
  if (!z_table.empty()) return z_table.at(psi_w, true);
  const double passage = 2 * std::numbers::pi / blades;
  return psi_w <= passage ? k1 * psi_w : k1 * passage + k2 * (psi_w - passage);
}

double HoverWakeGeometry::sheet_z(double x_release, double psi_w) const {
  return psi_w * (sheet_k_root + (sheet_k_tip - sheet_k_root) * x_release);
}

const char* HoverWakeGeometry::trajectory_source() const {
  if (radius_table.empty()) return z_table.empty() ? "Landgrebe" : "tabulated height";
  return z_table.empty() ? "tabulated radius" : "tabulated";
}

HoverWakeGeometry landgrebe_wake(double ct, double sigma, int blades, double twist_deg) {
  if (!(ct > 0) || !(sigma > 0) || blades < 1)
    throw std::invalid_argument("landgrebe_wake: needs C_T > 0, solidity > 0 and at least one blade");
  HoverWakeGeometry g;
  g.A = 0.78;
  g.Lambda = 0.145 + 27 * ct;
  g.k1 = -0.25 * (ct / sigma + 0.001 * twist_deg);
  g.k2 = -(1.41 + 0.0141 * twist_deg) * std::sqrt(ct / 2);
  g.sheet_k_root = -2.2 * std::sqrt(ct / 2);
  g.sheet_k_tip = -2.7 * std::sqrt(ct / 2);
  g.blades = blades;
  return g;
}

PrescribedWake::PrescribedWake(const HoverWakeGeometry& geometry, std::vector<WakeFilament> filaments,
                               const WakeDiscretisation& d)
    : geo_(geometry), filaments_(std::move(filaments)), d_(d) {
  if (!(d_.dpsi > 0) || !(d_.turns > 0))
    throw std::invalid_argument("PrescribedWake: the age step and the number of turns must be > 0");
}

Eigen::Vector3d PrescribedWake::point(const WakeFilament& f, int b, double psi_w) const {
  // blade b sits at azimuth 2 pi b / N_b; what it trailed at age psi_w left it at azimuth - psi_w
  const double az = 2 * std::numbers::pi * b / geo_.blades - psi_w;
  const double r = f.x_release * geo_.radius(psi_w);
  return {r * std::cos(az), r * std::sin(az), f.sheet ? geo_.sheet_z(f.x_release, psi_w) : geo_.z(psi_w)};
}

Eigen::Vector3d PrescribedWake::filament_velocity(const WakeFilament& f, int b, double from, double to,
                                                  const Eigen::Vector3d& p) const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (!(to > from) || f.gamma == 0.0) return v;
  // segment ends on the global age grid, so total = near + partial segment by segment
  double a0 = from;
  Eigen::Vector3d pa = point(f, b, a0);
  while (a0 < to) {
    const double a1 = std::min(to, (std::floor(a0 / d_.dpsi + 1e-9) + 1) * d_.dpsi);
    const Eigen::Vector3d pb = point(f, b, a1);
    v += segment_velocity(pa, pb, p, f.gamma, f.core_radius);
    a0 = a1, pa = pb;
  }
  return v;
}

Eigen::Vector3d PrescribedWake::total(const Eigen::Vector3d& p) const {
  const double end = 2 * std::numbers::pi * d_.turns;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int b = 0; b < geo_.blades; ++b)
    for (const auto& f : filaments_) v += filament_velocity(f, b, 0.0, end, p);
  return v;
}

Eigen::Vector3d PrescribedWake::near(const Eigen::Vector3d& p) const {
  const double end = 2 * std::numbers::pi * d_.turns;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (const auto& f : filaments_) v += filament_velocity(f, 0, 0.0, std::min(f.near_age, end), p);
  return v;
}

Eigen::Vector3d PrescribedWake::partial(const Eigen::Vector3d& p) const {
  const double end = 2 * std::numbers::pi * d_.turns;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int b = 0; b < geo_.blades; ++b)
    for (const auto& f : filaments_)
      v += filament_velocity(f, b, b == 0 ? std::min(f.near_age, end) : 0.0, end, p);
  return v;
}

namespace {

/// Linear interpolation in an increasing table, held constant outside it.
double table_at(std::span<const double> x, std::span<const double> y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  const double w = (at - x[hi - 1]) / (x[hi] - x[hi - 1]);
  return (1 - w) * y[hi - 1] + w * y[hi];
}

WakeFilament filament(double x, double gamma, double core, double cut_length, bool sheet) {
  return {x, gamma, core, cut_length / x, sheet};
}

}  // namespace

std::vector<WakeFilament> wake_filaments(std::span<const double> x, std::span<const double> gamma,
                                         const TrailerOptions& o) {
  if (x.size() < 2 || x.size() != gamma.size())
    throw std::invalid_argument("wake_filaments: needs at least two stations, one circulation each");
  if (o.inboard_trailers < 1) throw std::invalid_argument("wake_filaments: needs an inboard trailer");
  const auto peak = static_cast<std::size_t>(std::max_element(gamma.begin(), gamma.end()) - gamma.begin());
  const double g_max = gamma[peak], x_peak = std::max(x[peak], x.front() + 1e-6);
  std::vector<WakeFilament> out{filament(1.0, g_max, o.tip_core_radius, o.cut_length, false)};
  // nodes x_0 (root) .. x_N (peak); Gamma piecewise constant between them (the interval mean), a
  // filament at each node carrying the jump there; from the peak out, Gamma_max rolls up into the tip
  const int n = o.inboard_trailers;
  const double dx = (x_peak - x.front()) / n;
  double inboard = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double xi = x.front() + i * dx;
    const double outboard = i < n ? 0.5 * (table_at(x, gamma, xi) + table_at(x, gamma, xi + dx)) : g_max;
    out.push_back(filament(xi, inboard - outboard, 0.5 * dx, o.cut_length, o.sheet_descent));
    inboard = outboard;
  }
  return out;
}

}  // namespace rotor::flow
