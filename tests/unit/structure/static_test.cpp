// Static response against beam theory, observed convergence orders, and the steady equilibrium.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "rotor/structure/equilibrium.hpp"
#include "rotor/structure/loads.hpp"
#include "test_support.hpp"

namespace rotor::structure {
namespace {

using test::unit_blade;

SectionalLoads uniform_load(double r0, double r1, const Eigen::Vector3d& f, const Eigen::Vector3d& m) {
  return {{r0, r1}, {f, f}, {m, m}};
}

EquilibriumResult static_solve(const BeamModel& model, const Eigen::VectorXd& load) {
  const EquilibriumResult eq = solve_equilibrium(model, load);
  EXPECT_EQ(eq.status, Status::kSuccess) << eq.message;
  return eq;
}

// Cantilever under uniform f_z (small, so geometric nonlinearity is ~1e-10): Hermite elements with
// consistent loads are nodally exact, w_tip = q L^4 / (8 EI), w'_tip = q L^3 / (6 EI); between the nodes
// the cubic interpolation of the quartic solution converges as h^4.
TEST(Static, UniformFlapLoadMatchesBeamTheory) {
  const double q0 = 1e-4;
  auto exact = [&](double x) { return q0 * x * x * (6.0 - 4.0 * x + x * x) / 24.0; };
  double err_mid[2];
  for (int k = 0; k < 2; ++k) {
    const BeamModel model(unit_blade(0.0, 0.0, 4 << k, 5.0));
    const auto load = consistent_nodal_loads(model, uniform_load(0.0, 1.0, {0, 0, q0}, {0, 0, 0}));
    const EquilibriumResult eq = static_solve(model, load);
    const int tip = model.num_nodes() - 1;
    EXPECT_NEAR(eq.q[dof_index(tip, kW)] / (q0 / 8.0), 1.0, 1e-7);
    EXPECT_NEAR(-eq.q[dof_index(tip, kThetaY)] / (q0 / 6.0), 1.0, 1e-7);
    std::vector<double> mids;
    for (int e = 0; e < model.num_elements(); ++e) mids.push_back((e + 0.5) / model.num_elements());
    err_mid[k] = 0.0;
    for (const BladePoint& p : evaluate_blade(model, eq.q, mids)) {
      err_mid[k] = std::max(err_mid[k], std::abs(p.displacement.z() - exact(p.radius)) / (q0 / 8.0));
    }
  }
  EXPECT_NEAR(test::observed_order(err_mid[0], err_mid[1], 2.0), 4.0, 0.2);
}

// Tip torque: phi_tip = M L / GJ. Uniform distributed torque m: phi = m (L x - x^2 / 2) / GJ, nodally exact
// with linear elements, and the linear interpolation converges as h^2 between nodes.
TEST(Static, TorqueMatchesShaftTheory) {
  const double mt = 1e-4, gj = 2.0;
  BladeDefinition d = unit_blade(0.0, 0.0, 8, 5.0);
  d.sections.sections[0].gj = gj;
  const BeamModel model(d);
  Eigen::VectorXd tip_load = Eigen::VectorXd::Zero(model.num_dofs());
  tip_load[dof_index(model.num_nodes() - 1, kThetaX)] = mt;
  EXPECT_NEAR(static_solve(model, tip_load).q[dof_index(model.num_nodes() - 1, kThetaX)] / (mt / gj), 1.0,
              1e-8);

  auto exact = [&](double x) { return mt * (x - 0.5 * x * x) / gj; };
  double err_mid[2];
  for (int k = 0; k < 2; ++k) {
    d.elements = 4 << k;
    const BeamModel m(d);
    const auto load = consistent_nodal_loads(m, uniform_load(0.0, 1.0, {0, 0, 0}, {mt, 0, 0}));
    const EquilibriumResult eq = static_solve(m, load);
    EXPECT_NEAR(eq.q[dof_index(m.num_nodes() - 1, kThetaX)], exact(1.0), 1e-8 * exact(1.0));
    std::vector<double> mids;
    for (int e = 0; e < m.num_elements(); ++e) mids.push_back((e + 0.5) / m.num_elements());
    err_mid[k] = 0.0;
    for (const BladePoint& p : evaluate_blade(m, eq.q, mids)) {
      err_mid[k] = std::max(err_mid[k], std::abs(p.twist() - exact(p.radius)) / exact(1.0));
    }
  }
  EXPECT_NEAR(test::observed_order(err_mid[0], err_mid[1], 2.0), 2.0, 0.1);
}

// Rotating blade under a uniform flap load: no closed form, so the order comes from three meshes
// (Richardson). The tension varies along the span, so nodal exactness is lost; Hermite gives h^4.
TEST(Static, RotatingTipDeflectionConvergesAtFourthOrder) {
  double tip[3];
  for (int k = 0; k < 3; ++k) {
    const BeamModel model(unit_blade(0.2, 5.0, 4 << k, 5.0));
    const auto load = consistent_nodal_loads(model, uniform_load(0.2, 1.2, {0, 0, 1e-3}, {0, 0, 0}));
    tip[k] = static_solve(model, load).q[dof_index(model.num_nodes() - 1, kW)];
  }
  const double order = std::log((tip[0] - tip[1]) / (tip[1] - tip[2])) / std::log(2.0);
  EXPECT_NEAR(order, 4.0, 0.3) << tip[0] << " " << tip[1] << " " << tip[2];
  // Centrifugal stiffening: the rotating blade deflects less than the non-rotating q L^4 / 8 EI.
  EXPECT_LT(tip[2], 1e-3 / 8.0);
}

// Centrifugal stretch: EA u' = T(x) = m Omega^2 (R^2 - r^2) / 2, so u_tip = m Omega^2 / (2 EA) int (R^2 -
// r^2).
TEST(Static, CentrifugalStretchMatchesTension) {
  const double e = 0.2, tip_r = 1.2, omega = 10.0;
  BladeDefinition d = unit_blade(e, omega, 10, 5.0);
  d.sections.sections[0].ea = 1e4;
  const BeamModel model(d);
  const EquilibriumResult eq = static_solve(model, {});
  const double l = tip_r - e;
  const double integral = tip_r * tip_r * l - (std::pow(tip_r, 3) - std::pow(e, 3)) / 3.0;
  const double u_tip = omega * omega * integral / (2.0 * 1e4);
  // The -m Omega^2 u softening adds a relative m Omega^2 L^2 / EA ~ 1e-2 correction; bound it.
  EXPECT_NEAR(eq.q[dof_index(model.num_nodes() - 1, kU)] / u_tip, 1.0, 1.5e-2);
  EXPECT_GT(eq.q[dof_index(model.num_nodes() - 1, kU)], u_tip);
  // Root tension: exact on the undeformed blade; on the stretched blade the mass sits further out.
  const double t_root = 0.5 * omega * omega * (tip_r * tip_r - e * e);
  EXPECT_NEAR(model.tension(e, Eigen::VectorXd::Zero(model.num_dofs())), t_root, 1e-12 * t_root);
  EXPECT_GT(model.tension(e, eq.q), t_root);
}

// Precone without aerodynamic lift: the centrifugal force pulls a soft blade back toward the plane of
// rotation, so the tip rises less than on the rigid cone, and more slowly as Omega grows (it saturates).
TEST(Static, PreconedBladeBendsBackTowardRotorPlane) {
  BladeDefinition d = unit_blade(0.1, 6.0, 16, 5.0);
  d.precone = 0.05;
  const BeamModel model(d);
  const EquilibriumResult eq = static_solve(model, {});
  const double rigid_tip_height = 1.0 * std::sin(0.05);
  const double tip_w =
      model.reference_position(model.num_nodes() - 1).z() + eq.q[dof_index(model.num_nodes() - 1, kW)];
  EXPECT_GT(tip_w, 0.0);
  EXPECT_LT(tip_w, 0.5 * rigid_tip_height);
  EXPECT_LT(eq.iterations, 15);
}

// Non-convergence is a status value, never an exception.
TEST(Static, NonConvergenceIsAStatus) {
  BladeDefinition d = unit_blade(0.1, 6.0, 8, 5.0);
  d.precone = 0.1;
  d.collective = 0.3;
  const BeamModel model(d);
  EquilibriumOptions opt;
  opt.max_iterations = 1;
  opt.tolerance = 1e-14;
  EquilibriumResult eq;
  EXPECT_NO_THROW(eq = solve_equilibrium(model, {}, opt));
  EXPECT_EQ(eq.status, Status::kNotConverged);
  EXPECT_FALSE(eq.message.empty());
}

}  // namespace
}  // namespace rotor::structure

namespace rotor::structure {
namespace {

// The tangent of assemble() is the derivative of the equilibrium residual (finite differences), on a
// coned, pitched blade bent back by the centrifugal field so the steady moments matter. The modal
// stiffness of the low modes agrees to a few 1e-4: the tangent leaves out the follower part of the
// propeller moment and the tension's dependence on the geometry (without the moment stiffness the
// two flap modes and a lag-torsion mode miss the bound, by up to 1.3e-3).
TEST(Static, TangentMatchesResidualDerivativeAtBentEquilibrium) {
  BladeDefinition d = unit_blade(0.1, 6.0, 8, 5.0);
  d.precone = 0.1;
  d.collective = 0.2;
  d.sections.sections[0].gj = 0.3;
  const BeamModel model(d, test::no_coriolis());
  const EquilibriumResult eq = solve_equilibrium(model);
  ASSERT_EQ(eq.status, Status::kSuccess);
  const StructuralMatrices m = model.assemble(eq.q);
  const Eigen::MatrixXd k = Eigen::MatrixXd(m.stiffness);
  const int n = model.num_free_dofs();
  auto residual = [&](const Eigen::VectorXd& q) {
    return Eigen::VectorXd(model.reduce(model.centrifugal_load(q) - model.internal_force(q)));
  };
  // Perturb as the modal DOF are defined: translations add, rotations compose as spatial increments
  // R' = exp(h e_k) R (the nodal DOF hold the total rotation vector).
  auto perturbed = [&](int free_dof, double h) {
    Eigen::VectorXd q = eq.q;
    int full = 0;
    while (model.free_index(full) != free_dof) ++full;
    const int node = full / kDofsPerNode, local = full % kDofsPerNode;
    if (local < 3) {
      q[full] += h;
      return q;
    }
    const Eigen::Vector3d theta = q.segment<3>(dof_index(node, kThetaX));
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(local - 3)).toRotationMatrix() *
        (theta.norm() > 0 ? Eigen::AngleAxisd(theta.norm(), theta.normalized()).toRotationMatrix()
                          : Eigen::Matrix3d::Identity());
    const Eigen::AngleAxisd aa(r);
    q.segment<3>(dof_index(node, kThetaX)) = aa.angle() * aa.axis();
    return q;
  };
  Eigen::MatrixXd k_fd(n, n);
  for (int j = 0; j < n; ++j) {
    k_fd.col(j) = -(residual(perturbed(j, 1e-6)) - residual(perturbed(j, -1e-6))) / 2e-6;
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(k, Eigen::MatrixXd(m.mass));
  for (int i = 0; i < 6; ++i) {
    const Eigen::VectorXd x = es.eigenvectors().col(i);
    EXPECT_NEAR(x.dot(k_fd * x) / x.dot(k * x), 1.0, 5e-4) << "mode " << i;
  }
}

}  // namespace
}  // namespace rotor::structure
