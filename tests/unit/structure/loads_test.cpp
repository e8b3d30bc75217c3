// Sectional loads -> consistent nodal loads, and nodal motion -> blade motion at arbitrary stations.

#include "rotor/structure/loads.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace rotor::structure {
namespace {

// Stations that do not coincide with nodes, a kink inside an element, partial span coverage.
SectionalLoads awkward_loads() {
  SectionalLoads l;
  l.radius = {0.33, 0.51, 0.874, 1.07};
  l.force = {{1.0, -2.0, 3.0}, {0.5, 4.0, -1.0}, {2.0, 1.0, 6.0}, {0.0, -3.0, 2.0}};
  l.moment = {{0.2, 0.0, -0.1}, {0.4, 0.3, 0.0}, {-0.1, 0.2, 0.5}, {0.3, -0.2, 0.1}};
  return l;
}

// Exact integrals of the piecewise-linear loads (trapezoid rule is exact on linear pieces).
void exact_resultants(const SectionalLoads& l, const Eigen::Vector3d& origin, Eigen::Vector3d& force,
                      Eigen::Vector3d& moment) {
  force.setZero();
  moment.setZero();
  for (std::size_t i = 0; i + 1 < l.radius.size(); ++i) {
    const double a = l.radius[i], b = l.radius[i + 1], h = b - a;
    // Simpson on each piece: exact for the quadratic r x f(r).
    for (int k = 0; k <= 2; ++k) {
      const double w = (k == 1 ? 4.0 : 1.0) * h / 6.0, t = 0.5 * k;
      const Eigen::Vector3d f = (1 - t) * l.force[i] + t * l.force[i + 1];
      const Eigen::Vector3d m = (1 - t) * l.moment[i] + t * l.moment[i + 1];
      const Eigen::Vector3d r(a + t * h, 0.0, 0.0);
      force += w * f;
      moment += w * ((r - origin).cross(f) + m);
    }
  }
}

TEST(Loads, ConsistentNodalLoadsConserveForceAndMoment) {
  const BeamModel model(test::unit_blade(0.2, 0.0, 7, 3.0));
  const SectionalLoads l = awkward_loads();
  const Eigen::VectorXd f = consistent_nodal_loads(model, l);
  const Eigen::Vector3d origin(0.2, 0.0, 0.0);
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  for (int n = 0; n < model.num_nodes(); ++n) {
    const Eigen::Vector3d fn = f.segment<3>(dof_index(n, kU)), mn = f.segment<3>(dof_index(n, kThetaX));
    force += fn;
    moment += (model.reference_position(n) - origin).cross(fn) + mn;
  }
  Eigen::Vector3d ef, em;
  exact_resultants(l, origin, ef, em);
  EXPECT_LT((force - ef).norm(), 1e-13);
  EXPECT_LT((moment - em).norm(), 1e-13);
}

// Virtual work: for a field the elements represent exactly (cubic w, linear twist) the nodal loads do the
// same work as the distributed ones.
TEST(Loads, VirtualWorkIsExactForRepresentableFields) {
  const BeamModel model(test::unit_blade(0.2, 0.0, 5, 3.0));
  const SectionalLoads l = awkward_loads();
  auto w = [](double r) { return 0.1 * r * r * r - 0.3 * r + 0.05; };
  auto dw = [](double r) { return 0.3 * r * r - 0.3; };
  auto phi = [](double r) { return 0.2 * r - 0.04; };
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_dofs());
  for (int n = 0; n < model.num_nodes(); ++n) {
    const double r = model.node_span()[n];
    q[dof_index(n, kW)] = w(r);
    q[dof_index(n, kThetaY)] = -dw(r);
    q[dof_index(n, kThetaX)] = phi(r);
  }
  const double nodal_work = consistent_nodal_loads(model, l).dot(q);
  double exact = 0.0;
  for (std::size_t i = 0; i + 1 < l.radius.size(); ++i) {  // 4-point Gauss per piece: degree 4 integrand
    const GaussRule g = gauss_rule(4);
    const double a = l.radius[i], b = l.radius[i + 1];
    for (int k = 0; k < g.n; ++k) {
      const double t = g.xi[k], r = a + t * (b - a);
      const Eigen::Vector3d f = (1 - t) * l.force[i] + t * l.force[i + 1];
      const Eigen::Vector3d m = (1 - t) * l.moment[i] + t * l.moment[i + 1];
      exact += g.weight[k] * (b - a) * (f.z() * w(r) + m.x() * phi(r) + m.y() * (-dw(r)));
    }
  }
  EXPECT_NEAR(nodal_work, exact, 1e-14);
}

TEST(Loads, BladeEvaluationInterpolatesHermiteAndLinear) {
  const BeamModel model(test::unit_blade(0.2, 0.0, 4, 3.0));
  auto v = [](double r) { return 0.2 * r * r * r - 0.1 * r * r + 0.01; };
  auto dv = [](double r) { return 0.6 * r * r - 0.2 * r; };
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_dofs()), qdot = q;
  for (int n = 0; n < model.num_nodes(); ++n) {
    const double r = model.node_span()[n];
    q[dof_index(n, kV)] = v(r);
    q[dof_index(n, kThetaZ)] = dv(r);
    q[dof_index(n, kThetaX)] = 0.3 * r;
    qdot[dof_index(n, kW)] = 2.0 * r;
  }
  for (const BladePoint& p : evaluate_blade(model, q, {0.2, 0.37, 0.71, 1.0, 1.2})) {
    EXPECT_NEAR(p.displacement.y(), v(p.radius), 1e-15);
    EXPECT_NEAR(p.lag_slope(), dv(p.radius), 1e-14);
    EXPECT_NEAR(p.twist(), 0.3 * p.radius, 1e-15);
  }
  const NodeMotion nm = sample_node_motion(model, q, qdot);
  ASSERT_EQ(nm.radius.size(), static_cast<std::size_t>(model.num_nodes()));
  EXPECT_DOUBLE_EQ(nm.displacement.back().y(), v(1.2));
  EXPECT_DOUBLE_EQ(nm.velocity.back().z(), 2.4);
}

TEST(Loads, OutsideStationsLoadIsZeroAndBadInputThrows) {
  const BeamModel model(test::unit_blade(0.2, 0.0, 4, 3.0));
  SectionalLoads l{{0.9, 1.0}, {{0, 0, 1}, {0, 0, 1}}, {{0, 0, 0}, {0, 0, 0}}};
  const Eigen::VectorXd f = consistent_nodal_loads(model, l);
  double fz = 0.0;
  for (int n = 0; n < model.num_nodes(); ++n) fz += f[dof_index(n, kW)];
  EXPECT_NEAR(fz, 0.1, 1e-15);
  EXPECT_EQ(f[dof_index(1, kW)], 0.0);
  l.radius = {1.0, 0.9};
  EXPECT_THROW(consistent_nodal_loads(model, l), std::invalid_argument);
  l.radius = {0.9};
  EXPECT_THROW(consistent_nodal_loads(model, l), std::invalid_argument);
}

}  // namespace
}  // namespace rotor::structure
