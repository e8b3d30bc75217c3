#include "rotor/flow/inflow.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rotor/flow/rotor_loads.hpp"

namespace rotor::flow {

// ---------------------------------------------------------------- (a) hover / axial BEM
double prandtl_loss_factor(int blade_count, double x, double phi, bool tip, bool root) {
  if (phi <= 0.0) return 1.0;
  double F = 1.0;
  if (tip) {
    if (x >= 1.0) return 0.0;
    const double f = 0.5 * blade_count * (1.0 - x) / (x * phi);
    F *= 2.0 / kRotorAeroPi * std::acos(std::exp(-f));
  }
  if (root) {
    if (x <= 0.0 || x >= 1.0) return 0.0;
    const double f = 0.5 * blade_count * x / ((1.0 - x) * phi);
    F *= 2.0 / kRotorAeroPi * std::acos(std::exp(-f));
  }
  return F;
}

namespace {

struct BemEval {
  BemStation s;
  double residual = 0.0;  ///< blade element minus momentum dC_T/dx
};

BemEval evaluate_station(const RotorGeometry& g, const OperatingState& op, const Atmosphere& air,
                         const AirfoilModel& airfoil, const HoverBemOptions& o, double x, double lambda_i) {
  BemEval e;
  BemStation& s = e.s;
  s.x = x;
  s.lambda_i = lambda_i;
  s.lambda = op.mu_z() + lambda_i;
  const double sigma = g.local_solidity(x);
  const double theta = blade_pitch(g, op, x, 0.0) - op.theta1c;  // collective + twist only
  const double tip_mach = op.omega * g.radius / air.speed_of_sound;
  s.phi = std::atan2(s.lambda, x);
  s.tip_loss = (o.tip_loss || o.root_loss)
                   ? prandtl_loss_factor(g.blade_count, x, s.phi, o.tip_loss, o.root_loss)
                   : 1.0;
  if (o.small_angle) {
    s.alpha = theta - s.lambda / x;
    s.mach = x * tip_mach;
    s.coefficients = airfoil.coefficients(s.alpha, s.mach);
    s.dct_dx = 0.5 * sigma * x * x * s.coefficients.cl;
    s.dcq_dx = 0.5 * sigma * x * x * (s.coefficients.cl * s.lambda / x + s.coefficients.cd) * x;
  } else {
    const double q2 = x * x + s.lambda * s.lambda;
    s.alpha = theta - s.phi;
    s.mach = std::sqrt(q2) * tip_mach;
    s.coefficients =
        airfoil.coefficients(std::clamp(s.alpha, -0.5 * kRotorAeroPi, 0.5 * kRotorAeroPi), s.mach);
    const double cp = std::cos(s.phi), sp = std::sin(s.phi);
    s.dct_dx = 0.5 * sigma * q2 * (s.coefficients.cl * cp - s.coefficients.cd * sp);
    s.dcq_dx = 0.5 * sigma * q2 * (s.coefficients.cl * sp + s.coefficients.cd * cp) * x;
  }
  const double momentum = 4.0 * s.tip_loss * x * lambda_i * std::abs(s.lambda);
  e.residual = s.dct_dx - momentum;
  return e;
}

}  // namespace

HoverBemResult solve_hover_bem(const RotorGeometry& g, const OperatingState& op, const Atmosphere& air,
                               const AirfoilModel& airfoil, std::span<const double> x_stations,
                               const HoverBemOptions& o) {
  if (op.mu_x() != 0.0)
    throw std::invalid_argument(
        "solve_hover_bem: OperatingState.mu * cos(shaft_tilt) must be 0 (hover or "
        "axial flight); use the forward-flight inflow models instead");
  if (op.mu_z() < 0.0)
    throw std::invalid_argument("solve_hover_bem: descent (mu_z < 0) is outside momentum theory");
  if (x_stations.size() < 2) throw std::invalid_argument("solve_hover_bem: need at least two stations");
  for (std::size_t i = 0; i < x_stations.size(); ++i) {
    if (!(x_stations[i] > 0.0 && x_stations[i] <= 1.0))
      throw std::invalid_argument("solve_hover_bem: station " + std::to_string(i) + " outside (0, 1]");
    if (i > 0 && !(x_stations[i] > x_stations[i - 1]))
      throw std::invalid_argument("solve_hover_bem: stations must be strictly increasing");
  }

  HoverBemResult out;
  out.converged = true;
  for (double x : x_stations) {
    auto f = [&](double li) { return evaluate_station(g, op, air, airfoil, o, x, li); };
    // The residual decreases with lambda_i (less lift, more momentum). Bracket the root.
    double lo = 0.0, hi = 0.0;
    BemEval elo = f(0.0);
    if (elo.residual >= 0.0) {
      hi = 0.05;
      while (f(hi).residual > 0.0 && hi < 1e3) hi *= 2.0;
    } else {
      lo = -0.05;
      while (f(lo).residual < 0.0 && lo > -1e3) lo *= 2.0;
      hi = 0.0;
    }
    BemEval mid = elo;
    bool ok = false;
    for (int it = 0; it < o.max_iterations; ++it) {
      const double m = 0.5 * (lo + hi);
      mid = f(m);
      if (mid.residual > 0.0)
        lo = m;
      else
        hi = m;
      if (hi - lo < o.tolerance) {
        ok = true;
        break;
      }
    }
    mid = f(0.5 * (lo + hi));
    mid.s.converged = ok && std::abs(hi) < 1e3 && std::abs(lo) < 1e3;
    out.converged = out.converged && mid.s.converged;
    out.stations.push_back(mid.s);
  }
  std::vector<double> xs(x_stations.begin(), x_stations.end()), dct, dcq;
  for (const auto& s : out.stations) {
    dct.push_back(s.dct_dx);
    dcq.push_back(s.dcq_dx);
  }
  out.ct = integrate_trapezoid(xs, dct);
  out.cq = integrate_trapezoid(xs, dcq);
  out.cp = out.cq;
  return out;
}

// ---------------------------------------------------------------- (b) momentum and linear inflow
MomentumInflow glauert_inflow(double ct, double mu_x, double mu_z, double tolerance, int max_iterations) {
  MomentumInflow m;
  double lam = mu_z + std::sqrt(std::abs(ct) / 2.0);
  for (int it = 1; it <= max_iterations; ++it) {
    const double v2 = mu_x * mu_x + lam * lam;
    const double v = std::sqrt(v2);
    const double f = lam - mu_z - ct / (2.0 * v);
    const double df = 1.0 + ct * lam / (2.0 * v2 * v);
    double step = f / df;
    // damp steps that would cross lambda = 0 from above (keep the physical branch)
    if (lam > 0.0 && lam - step <= 0.0) step = 0.5 * lam;
    lam -= step;
    m.iterations = it;
    if (std::abs(step) < tolerance * std::max(1.0, std::abs(lam))) {
      m.converged = true;
      break;
    }
  }
  m.lambda = lam;
  m.lambda_i = lam - mu_z;
  m.wake_skew = std::atan2(mu_x, lam);
  return m;
}

LinearInflowFactors linear_inflow_factors(LinearInflowModel model, double chi, double mu_x, double lambda) {
  LinearInflowFactors k;
  switch (model) {
    case LinearInflowModel::kColeman:
      k.kx = std::tan(0.5 * chi);
      break;
    case LinearInflowModel::kDrees: {
      const double s = std::sin(chi);
      k.kx = std::abs(s) < 1e-12 ? 0.0 : 4.0 / 3.0 * (1.0 - std::cos(chi) - 1.8 * mu_x * mu_x) / s;
      k.ky = -2.0 * mu_x;
      break;
    }
    case LinearInflowModel::kPittPeters:
      k.kx = 15.0 * kRotorAeroPi / 32.0 * std::tan(0.5 * chi);
      break;
    case LinearInflowModel::kWhiteBlake:
      k.kx = std::sqrt(2.0) * std::sin(chi);
      break;
    case LinearInflowModel::kPayne: {
      const double r = mu_x / lambda;
      k.kx = 4.0 / 3.0 * r / (1.2 + r);
      break;
    }
    case LinearInflowModel::kHowlett:
      k.kx = std::sin(chi) * std::sin(chi);
      break;
  }
  return k;
}

double LinearInflow::induced(double x, double psi) const {
  return momentum.lambda_i * (1.0 + factors.kx * x * std::cos(psi) + factors.ky * x * std::sin(psi));
}

LinearInflow linear_inflow(double ct, double mu_x, double mu_z, LinearInflowModel model) {
  LinearInflow l;
  l.mu_z = mu_z;
  l.momentum = glauert_inflow(ct, mu_x, mu_z);
  l.factors = linear_inflow_factors(model, l.momentum.wake_skew, mu_x, l.momentum.lambda);
  return l;
}

// ---------------------------------------------------------------- (c) Pitt-Peters
Eigen::Matrix3d PittPetersInflow::apparent_mass() {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 0) = 128.0 / (75.0 * kRotorAeroPi);
  m(1, 1) = 16.0 / (45.0 * kRotorAeroPi);
  m(2, 2) = 16.0 / (45.0 * kRotorAeroPi);
  return m;
}

Eigen::Matrix3d PittPetersInflow::gain_shape(double chi) {
  const double X = std::tan(0.5 * chi);
  const double t = 15.0 * kRotorAeroPi / 64.0 * X;
  Eigen::Matrix3d l;
  // clang-format off
  l << 0.5, 0.0,                 -t,
       0.0, 2.0 * (1.0 + X * X), 0.0,
       t,   0.0,                 2.0 * (1.0 - X * X);
  // clang-format on
  return l;
}

Eigen::Matrix3d PittPetersInflow::gain_matrix(double chi, double v_t, double v_m) {
  return gain_shape(chi) * Eigen::Vector3d(1.0 / v_t, 1.0 / v_m, 1.0 / v_m).asDiagonal();
}

double PittPetersInflow::wake_skew(double mu_x, double mu_z) const {
  return std::atan2(mu_x, mu_z + state_(0));
}

PittPetersInflow::State PittPetersInflow::derivative(const State& s, const PittPetersForcing& f, double mu_x,
                                                     double mu_z) const {
  const double lam = mu_z + s(0);
  const double v_t = std::hypot(mu_x, lam);
  const double v_m = v_t > 0.0 ? (mu_x * mu_x + lam * (lam + s(0))) / v_t : 0.0;
  const double chi = std::atan2(mu_x, lam);
  // L^-1 = diag(V_T, V_m, V_m) Lt^-1 (no division by the mass-flow parameters, so V = 0 is fine)
  const Eigen::Matrix3d l_inv = Eigen::Vector3d(v_t, v_m, v_m).asDiagonal() * gain_shape(chi).inverse();
  const Eigen::Vector3d rhs = Eigen::Vector3d(f.ct, f.c1s, f.c1c) - l_inv * s;
  return apparent_mass().diagonal().cwiseInverse().asDiagonal() * rhs;
}

void PittPetersInflow::step(double h, const PittPetersForcing& f, double mu_x, double mu_z) {
  const State k1 = derivative(state_, f, mu_x, mu_z);
  const State k2 = derivative(state_ + 0.5 * h * k1, f, mu_x, mu_z);
  const State k3 = derivative(state_ + 0.5 * h * k2, f, mu_x, mu_z);
  const State k4 = derivative(state_ + h * k3, f, mu_x, mu_z);
  state_ += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

double PittPetersInflow::induced(double x, double psi) const {
  return state_(0) + state_(1) * x * std::sin(psi) + state_(2) * x * std::cos(psi);
}

}  // namespace rotor::flow
