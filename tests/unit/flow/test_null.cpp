// Null tests: undisturbed air seen from a moving, rotating and deforming grid stays undisturbed.
#include <gtest/gtest.h>

#include <cmath>

#include "rotor/flow/potential_solver.hpp"

using namespace rotor::flow;

class FlowNullMethod : public ::testing::TestWithParam<StepMethod> {};

TEST_P(FlowNullMethod, MovingRotatingDeformingGridKeepsPhiZero) {
  const int n = 25;
  const Grid g0 = make_sector_grid(n, n, 1.0, 3.0, 0.0, 1.5, 1.0);
  SolverOptions op;
  op.far_field = FarFieldType::Fixed;
  op.dt = 0.05;
  op.newton_iterations = 3;
  op.step_method = GetParam();
  FrameMotion fr;
  fr.hub_velocity = Vec3{0.0, 0.6, -0.1};
  fr.omega = 0.2;  // rotation about +z: V_f = Omega z x r varies over the (y, z) plane
  PotentialSolver s(g0, fr, op);
  double phimax = 0, rhodev = 0;
  for (int step = 0; step < 30; ++step) {
    // interior shearing deformation with a decay that vanishes on the boundary
    std::vector<Vec3> x = s.grid().x;
    const double t = (step + 1) * op.dt;
    for (int j = 1; j < n - 1; ++j)
      for (int i = 1; i < n - 1; ++i) {
        const double u = static_cast<double>(i) / (n - 1), v = static_cast<double>(j) / (n - 1);
        const double f = std::sin(kPi * u) * std::sin(kPi * v);
        const Vec3 x0 = g0.x[g0.idx(i, j, 0)];
        x[g0.idx(i, j, 0)] = x0 + Vec3{0.0, 0.03 * f * std::sin(3.0 * t), 0.02 * f * std::sin(5.0 * t)};
      }
    s.set_grid_positions(x);
    fr.hub_velocity.y = 0.6 + 0.1 * std::sin(t);  // time-varying frame velocity as in forward flight
    s.set_frame(fr);
    ASSERT_EQ(s.step(), SolveStatus::Ok);
    for (std::size_t k = 0; k < g0.size(); ++k) {
      phimax = std::max(phimax, std::abs(s.phi()[k]));
      rhodev = std::max(rhodev, std::abs(s.density()[k] - 1.0));
    }
  }
  EXPECT_LT(phimax, 1e-13);
  EXPECT_LT(rhodev, 1e-13);
}

INSTANTIATE_TEST_SUITE_P(FlowNull, FlowNullMethod, ::testing::Values(StepMethod::Newton, StepMethod::AF),
                         [](const auto& info) { return info.param == StepMethod::Newton ? "Newton" : "AF"; });

TEST(FlowNull, NonFiniteInputIsReportedNotThrown) {
  const Grid g = make_sector_grid(9, 9, 1.0, 2.0, 0.0, 1.0, 0.5);
  SolverOptions op;
  op.far_field = FarFieldType::Fixed;
  PotentialSolver s(g, FrameMotion{}, op);
  s.phi()[g.idx(0, 4, 0)] = std::nan("");
  s.refresh();
  EXPECT_EQ(s.solve_steady(10, 1e-8), SolveStatus::NonFinite);
  EXPECT_EQ(s.step(), SolveStatus::NonFinite);
}
