// Coriolis (gyroscopic) effects, structure-physics.md section 1.2.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rotor/structure/eigen_solvers.hpp"
#include "rotor/structure/modal.hpp"
#include "test_support.hpp"

namespace rotor::structure {
namespace {

BladeDefinition mr1(double ea, double precone = 0.0) {
  auto d = rotor::structure::test::mr1_blade(1000.0, 20);
  d.sections.sections[0].ea = ea;
  d.precone = precone;
  return d;
}

ModalResult modes(const BladeDefinition& d, bool coriolis) {
  PhysicsOptions ph;
  ph.coriolis = coriolis;
  const BeamModel model(d, ph);
  ModalOptions opt;
  opt.modes = 10;
  return modal_analysis(model, Eigen::VectorXd::Zero(model.num_dofs()), opt);
}

// Lag-axial Coriolis coupling lowers lag 1 only slightly with a realistic EA (about -0.1 %), more with a
// softer (extensible) blade; with no precone the flap modes do not feel Coriolis at all.
TEST(Coriolis, LowersLagSlightlyAndLeavesFlapAlone) {
  double drop[2];
  const double eas[2] = {1e8, 1e6};
  for (int k = 0; k < 2; ++k) {
    const ModalResult with = modes(mr1(eas[k]), true), without = modes(mr1(eas[k]), false);
    ASSERT_TRUE(with.gyroscopic);
    ASSERT_EQ(with.status, Status::kSuccess);
    drop[k] = 1.0 - with.frequency_hz(ModeKind::kLag, 1) / without.frequency_hz(ModeKind::kLag, 1);
    for (int i = 1; i <= 3; ++i) {
      EXPECT_NEAR(with.frequency_hz(ModeKind::kFlap, i) / without.frequency_hz(ModeKind::kFlap, i), 1.0,
                  1e-7);
    }
  }
  EXPECT_GT(drop[0], 0.0);
  EXPECT_LT(drop[0], 3e-3);
  EXPECT_GT(drop[1], 2.0 * drop[0]);
}

// With precone a flap displacement has a radial component, so the Coriolis matrix couples flap and lag;
// without precone (undeformed) it does not.
TEST(Coriolis, PreconeCouplesFlapAndLag) {
  for (double beta : {0.0, 0.05}) {
    const BeamModel model(mr1(1e8, beta));
    const StructuralMatrices m = model.assemble(Eigen::VectorXd::Zero(model.num_dofs()));
    double flap_lag = 0.0;
    for (int n = 1; n < model.num_nodes(); ++n) {
      for (int j = 1; j < model.num_nodes(); ++j) {
        flap_lag += std::abs(
            m.gyroscopic.coeff(model.free_index(dof_index(n, kW)), model.free_index(dof_index(j, kV))));
      }
    }
    if (beta == 0.0) {
      EXPECT_EQ(flap_lag, 0.0);
    } else {
      EXPECT_GT(flap_lag, 0.0);
    }
  }
}

// The gyroscopic solver with G = 0 reproduces the symmetric eigenvalues.
TEST(Coriolis, GyroscopicSolverReducesToSymmetricProblem) {
  const BeamModel model(mr1(1e8), test::no_coriolis());
  const StructuralMatrices m = model.assemble(Eigen::VectorXd::Zero(model.num_dofs()));
  const Eigen::SparseMatrix<double> zero(m.mass.rows(), m.mass.cols());
  const GyroscopicPairs gp = solve_gyroscopic_dense(m.stiffness, m.mass, zero, 6, -10.0);
  const EigenPairs ep = solve_shift_invert(m.stiffness, m.mass, 6, -1.0);
  ASSERT_EQ(gp.status, Status::kSuccess);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(gp.omega[i] / std::sqrt(ep.values[i]), 1.0, 1e-8);
    EXPECT_NEAR(gp.decay[i], 0.0, 1e-6 * gp.omega[i]);
  }
}

// Sparse (Arnoldi) and dense gyroscopic paths agree, with Coriolis and precone coupling present.
TEST(Coriolis, SparseAndDenseGyroscopicPathsAgree) {
  const BeamModel model(mr1(1e8, 0.05));
  const StructuralMatrices m = model.assemble(Eigen::VectorXd::Zero(model.num_dofs()));
  const GyroscopicPairs dense = solve_gyroscopic_dense(m.stiffness, m.mass, m.gyroscopic, 8, -10.0);
  const GyroscopicPairs sparse = solve_gyroscopic_sparse(m.stiffness, m.mass, m.gyroscopic, 8, -10.0);
  ASSERT_EQ(dense.status, Status::kSuccess);
  ASSERT_EQ(sparse.status, Status::kSuccess);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(sparse.omega[i] / dense.omega[i], 1.0, 1e-8) << "mode " << i;
  ModalOptions opt;
  opt.modes = 8;
  opt.method = EigenMethod::kSparse;
  const ModalResult a = modal_analysis(model, Eigen::VectorXd::Zero(model.num_dofs()), opt);
  opt.method = EigenMethod::kDense;
  const ModalResult b = modal_analysis(model, Eigen::VectorXd::Zero(model.num_dofs()), opt);
  for (std::size_t i = 0; i < a.modes.size(); ++i) {
    EXPECT_EQ(a.modes[i].kind, b.modes[i].kind);
    EXPECT_NEAR(a.modes[i].frequency_hz / b.modes[i].frequency_hz, 1.0, 1e-8);
  }
}

}  // namespace
}  // namespace rotor::structure
