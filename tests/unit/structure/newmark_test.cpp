// Newmark integrator: first on a 1-DOF oscillator, then on the beam operator.

#include "rotor/structure/newmark.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rotor/structure/damping.hpp"
#include "rotor/structure/equilibrium.hpp"
#include "rotor/structure/modal.hpp"
#include "test_support.hpp"

namespace rotor::structure {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
constexpr double kPi = std::numbers::pi;

SpMat scalar(double v) {
  SpMat a(1, 1);
  a.insert(0, 0) = v;
  return a;
}

Eigen::VectorXd vec1(double v) { return Eigen::VectorXd::Constant(1, v); }

// Undamped oscillator: the trapezoidal rule conserves x'^T M x' + x^T K x exactly, so only round-off drifts.
TEST(Newmark, OneDofUndampedConservesEnergy) {
  const double w = 2.0 * kPi;
  const Newmark nm(scalar(1.0), scalar(0.0), scalar(w * w), 1.0 / 37.0);
  NewmarkState s = nm.initial_state(vec1(1.0), vec1(0.0), vec1(0.0));
  const double e0 = nm.energy(s);
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {
    ASSERT_EQ(nm.step(s, vec1(0.0)), Status::kSuccess);
    worst = std::max(worst, std::abs(nm.energy(s) / e0 - 1.0));
  }
  EXPECT_LT(worst, 1e-11);
  EXPECT_NEAR(s.time, 10000.0 / 37.0, 1e-9);
}

// Period elongation of the average-acceleration rule is (w dt)^2 / 12: second order in dt.
double period_error(double steps_per_period) {
  const double w = 1.0, period = 2.0 * kPi;
  const double dt = period / steps_per_period;
  const Newmark nm(scalar(1.0), scalar(0.0), scalar(w * w), dt);
  NewmarkState s = nm.initial_state(vec1(1.0), vec1(0.0), vec1(0.0));
  // Time of the 20th downward zero crossing of q = cos(w t), linearly interpolated.
  int crossings = 0;
  double t_cross = 0.0;
  while (crossings < 20) {
    const NewmarkState prev = s;
    nm.step(s, vec1(0.0));
    if (prev.q[0] > 0.0 && s.q[0] <= 0.0) {
      ++crossings;
      t_cross = prev.time + dt * prev.q[0] / (prev.q[0] - s.q[0]);
    }
  }
  const double measured_period = (t_cross - 0.25 * period) / 19.0;
  return measured_period / period - 1.0;
}

TEST(Newmark, PeriodErrorIsSecondOrder) {
  const double e1 = period_error(20), e2 = period_error(40), e3 = period_error(80);
  EXPECT_GT(e1, 0.0);  // elongation
  EXPECT_NEAR(test::observed_order(e1, e2, 2.0), 2.0, 0.05);
  EXPECT_NEAR(test::observed_order(e2, e3, 2.0), 2.0, 0.05);
  EXPECT_NEAR(e2 / std::pow(2 * kPi / 40, 2), 1.0 / 12.0, 0.005);
}

// Static load applied at t = 0 on a damped oscillator: the response settles on K^-1 P.
TEST(Newmark, DampedStepResponseSettlesOnStaticSolution) {
  const Newmark nm(scalar(2.0), scalar(1.0), scalar(8.0), 0.01);
  NewmarkState s = nm.initial_state(vec1(0.0), vec1(0.0), vec1(0.0));
  for (int i = 0; i < 10000; ++i) nm.step(s, vec1(4.0));  // 25 decay times
  EXPECT_NEAR(s.q[0], 0.5, 1e-10);
}

TEST(Newmark, RejectsBadInput) {
  EXPECT_THROW(Newmark(scalar(1.0), scalar(0.0), scalar(1.0), 0.0), std::invalid_argument);
  EXPECT_THROW(Newmark(scalar(1.0), scalar(0.0), scalar(1.0), 0.1, {0.1, 0.5}), std::invalid_argument);
  const Newmark nm(scalar(1.0), scalar(0.0), scalar(1.0), 0.1);
  NewmarkState s = nm.initial_state(vec1(0.0), vec1(0.0), vec1(0.0));
  EXPECT_THROW(nm.step(s, Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

// The MR-1 like beam at its operating speed.
BladeDefinition mr1(int elements) {
  auto d = rotor::structure::test::mr1_blade(1000.0, elements);
  return d;
}

// Rayleigh damping fitted to 1 % at flap 1 and torsion 1: the free decay of the flap-1 mode shows that
// ratio (logarithmic decrement), within 2 %.
TEST(Newmark, DampedBeamDecaysAtPrescribedModalRatio) {
  const BeamModel model(mr1(8), test::no_coriolis());
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.num_dofs());
  const StructuralMatrices m = model.assemble(q0);
  ModalOptions opt;
  opt.modes = 6;
  const ModalResult modes = modal_analysis(model, q0, opt);
  const double w_flap = 2 * kPi * modes.frequency_hz(ModeKind::kFlap, 1);
  const double w_tors = 2 * kPi * modes.frequency_hz(ModeKind::kTorsion, 1);
  const RayleighCoefficients rc = rayleigh_from_modal(w_flap, 0.01, w_tors, 0.01);
  EXPECT_NEAR(rayleigh_ratio(rc, w_flap), 0.01, 1e-12);
  EXPECT_NEAR(rayleigh_ratio(rc, w_tors), 0.01, 1e-12);
  const Newmark nm(m.mass, rayleigh_matrix(rc, m.mass, m.stiffness), m.stiffness, (2 * kPi / w_flap) / 200.0);
  ASSERT_EQ(nm.status(), Status::kSuccess);
  const Mode* flap1 = nullptr;
  for (const Mode& md : modes.modes) {
    if (md.kind == ModeKind::kFlap && md.kind_index == 1) flap1 = &md;
  }
  ASSERT_NE(flap1, nullptr);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.num_free_dofs());
  NewmarkState s = nm.initial_state(model.reduce(1e-3 * flap1->shape), zero, zero);
  const int tip_w = model.free_index(dof_index(model.num_nodes() - 1, kW));
  std::vector<double> peaks;
  double prev2 = s.q[tip_w], prev1 = s.q[tip_w];
  for (int i = 0; i < 200 * 12; ++i) {
    nm.step(s, zero);
    if (prev1 > prev2 && prev1 >= s.q[tip_w] && prev1 > 0.0) peaks.push_back(prev1);
    prev2 = prev1;
    prev1 = s.q[tip_w];
  }
  ASSERT_GE(peaks.size(), 10u);
  const int n = static_cast<int>(peaks.size()) - 1;
  const double decrement = std::log(peaks.front() / peaks.back()) / n;
  const double zeta = decrement / std::sqrt(4 * kPi * kPi + decrement * decrement);
  EXPECT_NEAR(zeta / 0.01, 1.0, 0.02) << zeta;
}

// Gyroscopic forces do no work: with Coriolis in C (skew, so the LU path) the undamped beam still keeps its
// energy, and save/restore of the state value type reproduces a step bit for bit.
TEST(Newmark, GyroscopicBeamConservesEnergyAndRestoresState) {
  const BeamModel model(mr1(8));
  const StructuralMatrices m = model.assemble(Eigen::VectorXd::Zero(model.num_dofs()));
  ASSERT_GT(m.gyroscopic.norm(), 0.0);
  const Newmark nm(m.mass, m.gyroscopic, m.stiffness, 2e-4);
  ASSERT_EQ(nm.status(), Status::kSuccess);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.num_free_dofs());
  Eigen::VectorXd q = zero;
  q[model.free_index(dof_index(model.num_nodes() - 1, kV))] = 1e-3;
  q[model.free_index(dof_index(model.num_nodes() - 1, kU))] = 1e-6;
  NewmarkState s = nm.initial_state(q, zero, zero);
  const double e0 = nm.energy(s);
  for (int i = 0; i < 2000; ++i) nm.step(s, zero);
  EXPECT_NEAR(nm.energy(s) / e0, 1.0, 1e-9);

  const NewmarkState saved = s;
  Eigen::VectorXd load = zero;
  load[model.free_index(dof_index(model.num_nodes() - 1, kW))] = 5.0;
  nm.step(s, load);
  const NewmarkState first = s;
  s = saved;  // implicit-coupling sub-iteration: rewind and repeat
  nm.step(s, load);
  EXPECT_EQ((s.q - first.q).norm(), 0.0);
  EXPECT_EQ((s.qdot - first.qdot).norm(), 0.0);
  EXPECT_EQ(s.time, first.time);
}

}  // namespace
}  // namespace rotor::structure
