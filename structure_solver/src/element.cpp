#include "rotor/structure/element.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

#include "rotation.hpp"

namespace rotor::structure {
namespace {

using Row12 = Eigen::Matrix<double, 1, 12>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix6x12 = Eigen::Matrix<double, 6, 12>;
using detail::skew;

const Eigen::Matrix3d kInPlane = Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal();

Matrix6 block_rotation(const Eigen::Matrix3d& r) {
  Matrix6 r6 = Matrix6::Zero();
  r6.topLeftCorner<3, 3>() = r;
  r6.bottomRightCorner<3, 3>() = r;
  return r6;
}

// Everything about one Gauss point that several integrals need.
struct PointState {
  ShapeRows rows;
  Matrix6x12 b;  // local point kinematics
  SectionProperties p;
  double eg = 0.0;                   // c.g. ahead of the elastic axis [m]
  double twist = 0.0;                // section twist relative to the element frame [rad]
  Eigen::Vector3d c_hub;             // chord direction (toward the leading edge), hub axes
  Eigen::Vector3d x_cg;              // c.g. position, hub axes [m]
  Eigen::Matrix<double, 3, 6> b_cg;  // hub c.g. displacement from hub [dX, dtheta] of the elastic axis
  double dx = 0.0;                   // quadrature weight times length [m]
};

PointState point_state(const ElementGeometry& g, const ElementSections& s, const GaussRule& rule, int i) {
  PointState ps;
  const double xi = rule.xi[i];
  ps.rows = shape_rows(xi, g.length);
  ps.b = ps.rows.point();
  ps.p = s.props[i];
  ps.eg = ps.p.cg_offset - ps.p.ea_offset;
  const Vector12& d = g.local_deformation;
  ps.twist = s.twist_rel[i] + ps.rows.phi.dot(d);
  const Eigen::Vector3d c_local(0.0, std::cos(ps.twist), std::sin(ps.twist));
  ps.c_hub = g.frame * c_local;
  // The Hermite bow of the deformed element matters for the centrifugal load linearisation.
  const Eigen::Vector3d bow(0.0, ps.rows.v.dot(d), ps.rows.w.dot(d));
  const Eigen::Vector3d x_ea = g.node_a + xi * (g.node_b - g.node_a) + g.frame * bow;
  ps.x_cg = x_ea + ps.eg * ps.c_hub;
  ps.b_cg.leftCols<3>().setIdentity();
  ps.b_cg.rightCols<3>() = -ps.eg * skew(ps.c_hub);
  ps.dx = rule.weight[i] * g.length;
  return ps;
}

// Pitch of the chord out of the plane of rotation, for the propeller moment.
double chord_pitch(const Eigen::Vector3d& c_hub) { return std::asin(std::clamp(c_hub.z(), -1.0, 1.0)); }

double propeller_coefficient(const SectionProperties& p) { return p.mass * (p.km2 * p.km2 - p.km1 * p.km1); }

void add_elastic(const PointState& ps, Matrix12& k) {
  const auto& r = ps.rows;
  const double c = std::cos(ps.twist), s = std::sin(ps.twist);
  // Principal bending axes follow the section: EI tensor on (v'', w'') in element axes.
  const double ei_vv = ps.p.ei_lag * c * c + ps.p.ei_flap * s * s;
  const double ei_ww = ps.p.ei_flap * c * c + ps.p.ei_lag * s * s;
  const double ei_vw = (ps.p.ei_lag - ps.p.ei_flap) * s * c;
  k.noalias() += ps.dx * (ps.p.ea * r.du.transpose() * r.du + ei_vv * r.ddv.transpose() * r.ddv +
                          ei_ww * r.ddw.transpose() * r.ddw +
                          ei_vw * (r.ddv.transpose() * r.ddw + r.ddw.transpose() * r.ddv) +
                          ps.p.gj * r.dphi.transpose() * r.dphi);
}

void add_geometric(const PointState& ps, double tension, Matrix12& k) {
  const auto& r = ps.rows;
  k.noalias() +=
      ps.dx * tension *
      (r.dv.transpose() * r.dv + r.dw.transpose() * r.dw + ps.p.ka * ps.p.ka * r.dphi.transpose() * r.dphi);
}

// Hessian of the centrifugal potential on the hub point vector [dX, dtheta] of the elastic axis.
Matrix6 centrifugal_hessian(const PointState& ps, const Eigen::Vector3d& t_hub, double omega,
                            const PhysicsOptions& physics) {
  const double w2 = omega * omega;
  Matrix6 h = Matrix6::Zero();
  if (physics.inplane_softening) {
    // -m Omega^2 P on the c.g. point: lag and axial only, never flap (P has no z entry).
    h.noalias() -= ps.p.mass * w2 * ps.b_cg.transpose() * kInPlane * ps.b_cg;
    // Second-order part of the rotated c.g. offset (exponential map), the Hodges-Dowell e_g terms.
    const Eigen::Vector3d a = kInPlane * ps.x_cg;
    const Eigen::Matrix3d sym = 0.5 * (a * ps.c_hub.transpose() + ps.c_hub * a.transpose()) -
                                a.dot(ps.c_hub) * Eigen::Matrix3d::Identity();
    h.bottomRightCorner<3, 3>() -= ps.p.mass * w2 * ps.eg * sym;
  }
  double k_torsion = 0.0;
  switch (physics.torsion_term) {
    case TorsionCentrifugalTerm::kPropellerMoment:
      k_torsion = w2 * propeller_coefficient(ps.p) * std::cos(2.0 * chord_pitch(ps.c_hub));
      break;
    case TorsionCentrifugalTerm::kSeedKGT:
      k_torsion = w2 * ps.p.polar_inertia();
      break;
    case TorsionCentrifugalTerm::kNone:
      break;
  }
  h.bottomRightCorner<3, 3>() += k_torsion * t_hub * t_hub.transpose();
  return h;
}

}  // namespace

Eigen::Matrix<double, 6, 12> ShapeRows::point() const {
  Eigen::Matrix<double, 6, 12> b;
  b.row(0) = u;
  b.row(1) = v;
  b.row(2) = w;
  b.row(3) = phi;
  b.row(4) = -dw;
  b.row(5) = dv;
  return b;
}

ShapeRows shape_rows(double xi, double l) {
  assert(l > 0.0);
  const double x2 = xi * xi, x3 = x2 * xi;
  const double h[4] = {1 - 3 * x2 + 2 * x3, l * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, l * (x3 - x2)};
  const double dh[4] = {(-6 * xi + 6 * x2) / l, 1 - 4 * xi + 3 * x2, (6 * xi - 6 * x2) / l, 3 * x2 - 2 * xi};
  const double ddh[4] = {(-6 + 12 * xi) / (l * l), (-4 + 6 * xi) / l, (6 - 12 * xi) / (l * l),
                         (-2 + 6 * xi) / l};
  ShapeRows r;
  for (Row12* row : {&r.u, &r.v, &r.w, &r.phi, &r.du, &r.dv, &r.dw, &r.dphi, &r.ddv, &r.ddw}) row->setZero();
  r.u(0) = r.phi(3) = 1 - xi;
  r.u(6) = r.phi(9) = xi;
  r.du(0) = r.dphi(3) = -1 / l;
  r.du(6) = r.dphi(9) = 1 / l;
  // v uses (v, theta_z) = (v, v'); w uses (w, theta_y) = (w, -w'), hence the sign flips on the slopes.
  const int v_dof[4] = {1, 5, 7, 11}, w_dof[4] = {2, 4, 8, 10};
  const double w_sign[4] = {1, -1, 1, -1};
  for (int k = 0; k < 4; ++k) {
    r.v(v_dof[k]) = h[k];
    r.dv(v_dof[k]) = dh[k];
    r.ddv(v_dof[k]) = ddh[k];
    r.w(w_dof[k]) = w_sign[k] * h[k];
    r.dw(w_dof[k]) = w_sign[k] * dh[k];
    r.ddw(w_dof[k]) = w_sign[k] * ddh[k];
  }
  return r;
}

GaussRule gauss_rule(int n) {
  static const double x[7][6] = {
      {},
      {0.0},
      {-0.5773502691896257, 0.5773502691896257},
      {-0.7745966692414834, 0.0, 0.7745966692414834},
      {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526},
      {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640},
      {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969, 0.2386191860831969, 0.6612093864662645,
       0.9324695142031521}};
  static const double w[7][6] = {
      {},
      {2.0},
      {1.0, 1.0},
      {0.5555555555555556, 0.8888888888888888, 0.5555555555555556},
      {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538},
      {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665, 0.2369268850561891},
      {0.1713244923791704, 0.3607615730481386, 0.4679139345726910, 0.4679139345726910, 0.3607615730481386,
       0.1713244923791704}};
  if (n < 1 || n > 6) throw std::invalid_argument("gauss_points must be in 1..6");
  GaussRule rule;
  rule.n = n;
  for (int i = 0; i < n; ++i) {
    rule.xi[i] = 0.5 * (x[n][i] + 1.0);
    rule.weight[i] = 0.5 * w[n][i];
  }
  return rule;
}

Matrix12 element_rotation(const Eigen::Matrix3d& frame) {
  Matrix12 g = Matrix12::Zero();
  for (int k = 0; k < 4; ++k) g.block<3, 3>(3 * k, 3 * k) = frame.transpose();
  return g;
}

ElementMatrices element_matrices(const ElementGeometry& g, const ElementSections& s, const GaussRule& rule,
                                 double omega, const PhysicsOptions& physics) {
  Matrix12 m_l = Matrix12::Zero(), k_l = Matrix12::Zero(), g_l = Matrix12::Zero();
  const Matrix6 r6 = block_rotation(g.frame);
  const Eigen::Vector3d t_hub = g.frame.col(0);
  const Eigen::Matrix3d coriolis = 2.0 * omega * skew(Eigen::Vector3d::UnitZ());
  for (int i = 0; i < rule.n; ++i) {
    const PointState ps = point_state(g, s, rule, i);
    // Mass of the c.g. point plus the section's polar inertia about it, formed in hub axes.
    Matrix6 m_pt = ps.p.mass * ps.b_cg.transpose() * ps.b_cg;
    m_pt.bottomRightCorner<3, 3>() += ps.p.polar_inertia() * t_hub * t_hub.transpose();
    m_l.noalias() += ps.dx * ps.b.transpose() * (r6.transpose() * m_pt * r6) * ps.b;
    add_elastic(ps, k_l);
    add_geometric(ps, s.tension[i], k_l);
    const Matrix6 h = centrifugal_hessian(ps, t_hub, omega, physics);
    k_l.noalias() += ps.dx * ps.b.transpose() * (r6.transpose() * h * r6) * ps.b;
    if (physics.coriolis && omega != 0.0) {
      const Matrix6 g_pt = ps.p.mass * ps.b_cg.transpose() * coriolis * ps.b_cg;
      g_l.noalias() += ps.dx * ps.b.transpose() * (r6.transpose() * g_pt * r6) * ps.b;
    }
  }
  const Matrix12 t = element_rotation(g.frame);
  ElementMatrices out;
  out.mass = t.transpose() * m_l * t;
  out.stiffness = t.transpose() * k_l * t;
  out.gyroscopic = t.transpose() * g_l * t;
  // Symmetrise away round-off so the sparse symmetric solvers see exact symmetry.
  out.mass = 0.5 * (out.mass + out.mass.transpose()).eval();
  out.stiffness = 0.5 * (out.stiffness + out.stiffness.transpose()).eval();
  out.gyroscopic = 0.5 * (out.gyroscopic - out.gyroscopic.transpose()).eval();
  return out;
}

Vector12 element_centrifugal_load(const ElementGeometry& g, const ElementSections& s, const GaussRule& rule,
                                  double omega, const PhysicsOptions& physics) {
  const double w2 = omega * omega;
  Vector12 f_l = Vector12::Zero();
  if (w2 == 0.0) return f_l;
  const Eigen::Vector3d t_hub = g.frame.col(0);
  for (int i = 0; i < rule.n; ++i) {
    const PointState ps = point_state(g, s, rule, i);
    const Eigen::Vector3d force = ps.p.mass * w2 * (kInPlane * ps.x_cg);
    // Generalised force on the elastic-axis point: the c.g. force and its moment arm.
    Eigen::Matrix<double, 6, 1> gen;
    gen.head<3>() = force;
    gen.tail<3>() = ps.eg * ps.c_hub.cross(force);
    if (physics.torsion_term == TorsionCentrifugalTerm::kPropellerMoment) {
      // Nose-down "tennis racket" moment -1/2 m Omega^2 (km2^2 - km1^2) sin 2 theta about the axis.
      const double mx = -0.5 * w2 * propeller_coefficient(ps.p) * std::sin(2.0 * chord_pitch(ps.c_hub));
      gen.tail<3>() += mx * t_hub;
    }
    Eigen::Matrix<double, 6, 1> gen_local;
    gen_local.head<3>() = g.frame.transpose() * gen.head<3>();
    gen_local.tail<3>() = g.frame.transpose() * gen.tail<3>();
    f_l.noalias() += ps.dx * ps.b.transpose() * gen_local;
  }
  return element_rotation(g.frame).transpose() * f_l;
}

Matrix12 element_moment_stiffness(const ElementGeometry& g, const ElementSections& s, const GaussRule& rule) {
  Matrix12 k_l = Matrix12::Zero();
  for (int i = 0; i < rule.n; ++i) {
    const PointState ps = point_state(g, s, rule, i);
    add_elastic(ps, k_l);
    add_geometric(ps, s.tension[i], k_l);
  }
  Vector12 f_l = k_l * g.local_deformation;
  f_l(0) = f_l(6) = 0.0;
  if (f_l.squaredNorm() == 0.0) return Matrix12::Zero();
  const Eigen::Vector3d t = g.frame.col(0), c = g.frame.col(1), n = g.frame.col(2);
  const double l = (g.node_b - g.node_a).norm();
  // Frame rotation: about t the mean nodal twist, about c and n the chord's transverse motion.
  Eigen::Matrix<double, 3, 12> w = Eigen::Matrix<double, 3, 12>::Zero();
  w.block<3, 3>(0, 3) = w.block<3, 3>(0, 9) = 0.5 * t * t.transpose();
  w.block<3, 3>(0, 0) = (c * n.transpose() - n * c.transpose()) / l;
  w.block<3, 3>(0, 6) = -w.block<3, 3>(0, 0);
  Matrix12 k = Matrix12::Zero();
  for (int b = 0; b < 4; ++b) k.block<3, 12>(3 * b, 0) = -skew(g.frame * f_l.segment<3>(3 * b)) * w;
  return 0.5 * (k + k.transpose());
}

Vector12 element_internal_force(const ElementGeometry& g, const ElementSections& s, const GaussRule& rule) {
  Matrix12 k_l = Matrix12::Zero();
  for (int i = 0; i < rule.n; ++i) {
    const PointState ps = point_state(g, s, rule, i);
    add_elastic(ps, k_l);
    // The local deformation has no transverse nodal displacement (the frame follows the chord), so KG acts
    // only on the nodal rotations relative to the chord: the Hermite "bow" part of the tension effect. The
    // chord-rotation (string) part comes from the axial force turning with the frame; no double count.
    add_geometric(ps, s.tension[i], k_l);
  }
  return element_rotation(g.frame).transpose() * (k_l * g.local_deformation);
}

}  // namespace rotor::structure
