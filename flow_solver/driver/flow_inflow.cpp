#include "flow_inflow.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rotor::flow_driver {

double InflowHarmonics::at(double x, double psi) const {
  return l0 + l1s * x * std::sin(psi) + l1c * x * std::cos(psi);
}

AzimuthLoads::AzimuthLoads(double dpsi_rad) : dpsi_(dpsi_rad) {
  const auto n = static_cast<std::size_t>(std::max(1L, std::lround(2 * std::numbers::pi / dpsi_rad)));
  loads_.resize(n);
  passed_.assign(n, false);
}

std::size_t AzimuthLoads::bin(double psi) const {
  const double a = std::fmod(psi, 2 * std::numbers::pi);
  const auto b = static_cast<long>(std::lround((a < 0 ? a + 2 * std::numbers::pi : a) / dpsi_));
  return static_cast<std::size_t>(b) % loads_.size();
}

void AzimuthLoads::record(double psi, const flow::BladeLoadIntegrals& b) {
  loads_[bin(psi)] = b;
  passed_[bin(psi)] = true;
}

flow::BladeLoadIntegrals AzimuthLoads::at(double psi, const flow::BladeLoadIntegrals& fallback) const {
  return passed_[bin(psi)] ? loads_[bin(psi)] : fallback;
}

flow::RotorLoads rotor_loads_of(const RotorSetup& r, const AzimuthLoads& record, double psi,
                                const flow::BladeLoadIntegrals& now) {
  std::vector<flow::BladeLoadIntegrals> blades{now};
  std::vector<double> azimuth{psi};
  for (int b = 1; b < r.blades; ++b) {
    azimuth.push_back(psi + 2 * std::numbers::pi * b / r.blades);
    blades.push_back(record.at(azimuth.back(), now));
  }
  return flow::rotor_loads(blades, azimuth, r.omega_rad_s, r.radius_m, r.rho_inf);
}

namespace {

/// n numbers of in from pos on (pos advanced). @throws std::invalid_argument when in is short.
const double* take(const std::vector<double>& in, std::size_t& pos, std::size_t n) {
  if (pos + n > in.size()) throw std::invalid_argument("inflow state: fewer numbers than the model needs");
  const double* p = in.data() + pos;
  pos += n;
  return p;
}

void save_loads(std::vector<double>& out, const flow::BladeLoadIntegrals& b) {
  out.insert(out.end(), {b.thrust, b.torque, b.flap_moment});
}

flow::BladeLoadIntegrals load_loads(const std::vector<double>& in, std::size_t& pos) {
  const double* p = take(in, pos, 3);
  return {p[0], p[1], p[2]};
}

}  // namespace

void AzimuthLoads::save(std::vector<double>& out) const {
  for (std::size_t b = 0; b < loads_.size(); ++b) {
    out.push_back(passed_[b] ? 1.0 : 0.0);
    save_loads(out, loads_[b]);
  }
}

void AzimuthLoads::load(const std::vector<double>& in, std::size_t& pos) {
  for (std::size_t b = 0; b < loads_.size(); ++b) {
    passed_[b] = *take(in, pos, 1) != 0.0;
    loads_[b] = load_loads(in, pos);
  }
}

RotorInflow::RotorInflow(const RotorSetup& r) : r_(r) {}

namespace {

void save_vector(std::vector<double>& out, const std::vector<double>& v) {
  out.push_back(static_cast<double>(v.size()));
  out.insert(out.end(), v.begin(), v.end());
}

std::vector<double> load_vector(const std::vector<double>& in, std::size_t& pos) {
  const auto n = static_cast<std::size_t>(*take(in, pos, 1));
  const double* p = take(in, pos, n);
  return {p, p + n};
}

}  // namespace

void RotorInflow::save(std::vector<double>& out) const {
  if (r_.inflow == InflowModel::kPrescribedWake) {  // the wake the rigid start settled
    for (const auto* v : {&wake_x_, &wake_partial_, &wake_total_, &drive_gamma_, &ramp_from_})
      save_vector(out, *v);
    out.insert(out.end(), {drive_ct_, ramp_psi_});
    return;
  }
  if (!dynamic()) return;
  const auto& x = pitt_peters_.state();
  out.insert(out.end(), {x[0], x[1], x[2], harmonics_.l0, harmonics_.l1s, harmonics_.l1c, forcing_.thrust,
                         forcing_.torque, forcing_.power, forcing_.ct, forcing_.cq, forcing_.cp, forcing_.c1s,
                         forcing_.c1c, static_cast<double>(next_), static_cast<double>(window_.size())});
  for (const auto& b : window_) save_loads(out, b);
}

void RotorInflow::load(const std::vector<double>& in, std::size_t& pos) {
  if (r_.inflow == InflowModel::kPrescribedWake) {
    for (auto* v : {&wake_x_, &wake_partial_, &wake_total_, &drive_gamma_, &ramp_from_})
      *v = load_vector(in, pos);
    const double* p = take(in, pos, 2);
    drive_ct_ = p[0], ramp_psi_ = p[1];
    return;
  }
  if (!dynamic()) return;
  const double* p = take(in, pos, 16);
  pitt_peters_.set_state({p[0], p[1], p[2]});
  harmonics_ = {p[3], p[4], p[5]};
  forcing_ = {p[6], p[7], p[8], p[9], p[10], p[11], p[12], p[13]};
  next_ = static_cast<std::size_t>(p[14]);
  window_.resize(static_cast<std::size_t>(p[15]));
  for (auto& b : window_) b = load_loads(in, pos);
}

bool RotorInflow::dynamic() const {
  return r_.inflow == InflowModel::kDrees || r_.inflow == InflowModel::kPittPeters;
}

void RotorInflow::advance(const AzimuthLoads& record, double psi, const flow::BladeLoadIntegrals& now,
                          double mu_x, double mu_z, bool at_speed) {
  if (r_.inflow == InflowModel::kPittPeters) {
    forcing_ = rotor_loads_of(r_, record, psi, now);
    pitt_peters_.step(r_.dpsi_rad, forcing_.forcing(), mu_x, mu_z);
    const auto& s = pitt_peters_.state();
    harmonics_ = {s(0), s(1), s(2)};
  } else if (r_.inflow == InflowModel::kDrees) {
    if (record.empty()) return;  // no loads before the first step
    if (!at_speed) window_.clear(), next_ = 0;
    const auto n_rev = static_cast<std::size_t>(std::lround(2 * std::numbers::pi / r_.dpsi_rad));
    if (window_.size() < n_rev)
      window_.push_back(now);
    else
      window_[next_] = now, next_ = (next_ + 1) % n_rev;
    double thrust = 0.0, torque = 0.0;
    for (const auto& b : window_) thrust += b.thrust / window_.size(), torque += b.torque / window_.size();
    forcing_ = flow::rotor_loads_from_totals(r_.blades * thrust, r_.blades * torque, r_.omega_rad_s,
                                             r_.radius_m, r_.rho_inf);
    // Momentum theory has no induced inflow without thrust (and none upward in this model): a rotor at
    // C_T <= 0 gets none, which also keeps Glauert's iteration away from lambda = 0 in hover.
    if (forcing_.ct <= 0) {
      harmonics_ = {};
      return;
    }
    const auto lin = flow::linear_inflow(forcing_.ct, mu_x, mu_z, flow::LinearInflowModel::kDrees);
    const double l0 = lin.momentum.lambda_i;
    harmonics_ = {l0, l0 * lin.factors.ky, l0 * lin.factors.kx};
  }
}

namespace {

/// Bound circulation Gamma = fz / (rho Omega r) (Kutta-Joukowski, = c U_T C_l / 2) on Omega R^2.
void circulation(const RotorSetup& r, const WholeBladeLoads& wb, std::vector<double>& x,
                 std::vector<double>& gamma) {
  const double omega = r.omega_rad_s, R = r.radius_m;
  for (const double rr : wb.stations(r.root_radius_m, 0.25 * r.chord_m)) {
    x.push_back(rr / R);
    gamma.push_back(wb.at(rr).fz / (r.rho_inf * omega * rr) / (omega * R * R));
  }
}

}  // namespace

double peak_circulation(const RotorSetup& r, const WholeBladeLoads& wb) {
  std::vector<double> x, gamma;
  circulation(r, wb, x, gamma);
  return *std::max_element(gamma.begin(), gamma.end());
}

WakeUpdate RotorInflow::update_wake(const WholeBladeLoads& wb, double ct, const flow::Grid& g, double psi) {
  WakeUpdate u;
  std::vector<double> x, gamma;
  circulation(r_, wb, x, gamma);
  if (!(ct > 0) || !(*std::max_element(gamma.begin(), gamma.end()) > 0)) return u;
  if (drive_gamma_.size() == gamma.size()) {  // same stations as the last update: relax
    const double w = r_.wake.relaxation;
    for (std::size_t m = 0; m < gamma.size(); ++m)
      gamma[m] = drive_gamma_[m] + w * (gamma[m] - drive_gamma_[m]);
    ct = drive_ct_ + w * (ct - drive_ct_);
  }
  drive_gamma_ = gamma, drive_ct_ = ct;
  u.ct = ct;
  u.gamma_max = *std::max_element(gamma.begin(), gamma.end());
  const double R = r_.radius_m;
  flow::TrailerOptions o;
  o.inboard_trailers = kInboardTrailers;
  o.tip_core_radius = r_.wake.tip_core_chords * r_.chord_m / R;
  o.cut_length = r_.wake_cut_length_m / R;
  const double sigma = r_.blades * r_.chord_m / (std::numbers::pi * R);
  const double twist_deg = (r_.geometry.twist(1.0) - r_.geometry.twist(0.0)) * 180.0 / std::numbers::pi;
  u.geometry = flow::landgrebe_wake(ct, sigma, r_.blades, twist_deg);
  if (r_.wake.k1) u.geometry.k1 = *r_.wake.k1;  // a measured trajectory instead of Landgrebe's fit
  if (r_.wake.contraction_lambda) u.geometry.Lambda = *r_.wake.contraction_lambda;
  if (r_.wake.sheet_k_root) u.geometry.sheet_k_root = *r_.wake.sheet_k_root;
  if (r_.wake.sheet_k_tip) u.geometry.sheet_k_tip = *r_.wake.sheet_k_tip;
  u.geometry.radius_table = r_.wake.tip_radius;
  u.geometry.z_table = r_.wake.tip_height;
  const flow::PrescribedWake w(u.geometry, flow::wake_filaments(x, gamma, o));
  u.tip_near_age_deg = o.cut_length * 180.0 / std::numbers::pi;
  for (int k = g.k_root; k <= g.k_tip; ++k) {
    const double xk = g.station_r[static_cast<std::size_t>(k)] * r_.chord_m / R;
    const Eigen::Vector3d p{xk, 0.0, 0.0};
    u.x.push_back(xk);
    u.bem.push_back(bem_lambda_i(r_, xk));
    u.total.push_back(-w.total(p).z());
    u.near.push_back(-w.near(p).z());
    u.partial.push_back(-w.partial(p).z());
  }
  std::vector<double> applied;  // what is applied now (BEM, or the last wake part-way through its ramp)
  for (const auto& v : velocity(g, psi, 1.0)) applied.push_back(-v.z / r_.tip_mach);
  ramp_from_ = std::move(applied);
  ramp_psi_ = psi;
  wake_x_ = u.x, wake_partial_ = u.partial, wake_total_ = u.total;
  return u;
}

std::function<double(double)> RotorInflow::field(double psi, double bem_scale) const {
  if (dynamic()) return [h = harmonics_, psi](double x) { return h.at(x, psi); };
  if (r_.inflow == InflowModel::kPrescribedWake && !wake_x_.empty())
    return [x = wake_x_, l = wake_total_](double at) { return interpolate(x, l, at); };
  if (r_.inflow == InflowModel::kBem || r_.inflow == InflowModel::kPrescribedWake)
    return [&r = r_, bem_scale](double x) { return bem_scale * bem_lambda_i(r, x); };
  return [](double) { return 0.0; };
}

std::vector<flow::Vec3> RotorInflow::velocity(const flow::Grid& g, double psi, double bem_scale) const {
  if (r_.inflow == InflowModel::kPrescribedWake && !wake_x_.empty()) {
    const double w = std::clamp((psi - ramp_psi_) / (kWakeRampDeg * std::numbers::pi / 180.0), 0.0, 1.0);
    std::vector<flow::Vec3> v(static_cast<std::size_t>(g.nk), flow::Vec3{});
    for (int k = g.k_root; k <= g.k_tip; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const double lambda =
          (1 - w) * ramp_from_[kk] + w * wake_partial_[kk - static_cast<std::size_t>(g.k_root)];
      v[kk] = flow::Vec3{0.0, 0.0, -lambda * r_.tip_mach};
    }
    return v;
  }
  if (r_.inflow == InflowModel::kBem || r_.inflow == InflowModel::kPrescribedWake)
    return induced_velocity(r_, g, bem_scale);
  if (!dynamic()) return {};
  std::vector<flow::Vec3> v(static_cast<std::size_t>(g.nk), flow::Vec3{});
  for (int k = g.k_root; k <= g.k_tip; ++k) {
    const double x = g.station_r[static_cast<std::size_t>(k)] * r_.chord_m / r_.radius_m;
    v[static_cast<std::size_t>(k)] = flow::Vec3{0.0, 0.0, -harmonics_.at(x, psi) * r_.tip_mach};
  }
  return v;
}

}  // namespace rotor::flow_driver
