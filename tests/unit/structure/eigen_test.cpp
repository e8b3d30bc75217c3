// Dense and sparse (Spectra shift-invert over CHOLMOD or Eigen LDL^T) eigen paths agree.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rotor/structure/eigen_solvers.hpp"
#include "rotor/structure/modal.hpp"
#include "test_support.hpp"

namespace rotor::structure {
namespace {

BladeDefinition mr1_like(double rpm, int elements) {
  auto d = rotor::structure::test::mr1_blade(rpm, elements);
  d.collective = 0.1;  // couples flap and lag, so the test is not on decoupled blocks
  return d;
}

class ShiftInvert : public ::testing::TestWithParam<ShiftInvertBackend> {};

}  // namespace
// Short parameter text in test listings (ctest names); found by argument-dependent lookup.
void PrintTo(ShiftInvertBackend b, std::ostream* os) {
  *os << (b == ShiftInvertBackend::kCholmodLDLT ? "CholmodLDLT" : "SimplicialLDLT");
}
namespace {

TEST_P(ShiftInvert, AgreesWithDenseReference) {
  const BeamModel model(mr1_like(1000.0, 20), test::no_coriolis());
  const StructuralMatrices m = model.assemble(Eigen::VectorXd::Zero(model.num_dofs()));
  const int nev = 10;
  const EigenPairs dense = solve_dense(m.stiffness, m.mass, nev);
  const EigenPairs sparse = solve_shift_invert(m.stiffness, m.mass, nev, -1.0, GetParam());
  ASSERT_EQ(dense.status, Status::kSuccess);
  ASSERT_EQ(sparse.status, Status::kSuccess);
  for (int i = 0; i < nev; ++i) {
    EXPECT_NEAR(sparse.values[i] / dense.values[i], 1.0, 1e-5) << "mode " << i;
    // Residual check, independent of the dense reference's eps ||K|| / ||M|| limit (pitfall 15).
    const Eigen::VectorXd x = sparse.vectors.col(i);
    const double res =
        (m.stiffness * x - sparse.values[i] * (m.mass * x)).norm() / (sparse.values[i] * (m.mass * x).norm());
    EXPECT_LT(res, 1e-8) << "mode " << i;
  }
  const Eigen::MatrixXd gram = sparse.vectors.transpose() * m.mass * sparse.vectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(nev, nev)).norm(), 1e-8);
}

// LDL^T factorises an indefinite K - sigma M: an interior shift returns true eigenvalues near sigma.
TEST_P(ShiftInvert, InteriorShiftIsFine) {
  const BeamModel model(mr1_like(800.0, 12), test::no_coriolis());
  const StructuralMatrices m = model.assemble(Eigen::VectorXd::Zero(model.num_dofs()));
  const EigenPairs dense = solve_dense(m.stiffness, m.mass, 12);
  const double sigma = 0.5 * (dense.values[4] + dense.values[5]);
  const EigenPairs sparse = solve_shift_invert(m.stiffness, m.mass, 4, sigma, GetParam());
  ASSERT_EQ(sparse.status, Status::kSuccess);
  for (int i = 0; i < 4; ++i) {
    const double v = sparse.values[i];
    const double nearest = (dense.values.array() - v).abs().minCoeff();
    EXPECT_LT(nearest / v, 1e-6) << v;
  }
}

// Zero-offset hinges give an exactly zero lag eigenvalue: the default negative shift keeps K - sigma M
// factorisable.
TEST_P(ShiftInvert, SingularStiffnessWithNegativeShift) {
  BladeDefinition d = test::unit_blade(0.0, 5.0, 16, 2.0);
  d.root = RootCondition::hinged();
  const BeamModel model(d, test::no_coriolis());
  const StructuralMatrices m = model.assemble(Eigen::VectorXd::Zero(model.num_dofs()));
  const EigenPairs sparse = solve_shift_invert(m.stiffness, m.mass, 4, -26.0, GetParam());
  ASSERT_EQ(sparse.status, Status::kSuccess);
  EXPECT_NEAR(sparse.values[0], 0.0, 1e-8);
  EXPECT_NEAR(sparse.values[1], 25.0, 1e-6);  // flap 1 = Omega exactly
}

INSTANTIATE_TEST_SUITE_P(Backends, ShiftInvert,
                         ::testing::Values(ShiftInvertBackend::kCholmodLDLT, ShiftInvertBackend::kSimplicialLDLT),
                         [](const ::testing::TestParamInfo<ShiftInvertBackend>& i) {
                           return i.param == ShiftInvertBackend::kCholmodLDLT ? std::string("CholmodLDLT")
                                                                              : std::string("SimplicialLDLT");
                         });

// modal_analysis gives the same classified table from either path.
TEST(Modal, DenseAndSparseClassifyTheSame) {
  const BeamModel model(mr1_like(1000.0, 20), test::no_coriolis());
  ModalOptions opt;
  opt.modes = 10;
  opt.method = EigenMethod::kDense;
  const ModalResult a = modal_analysis(model, Eigen::VectorXd::Zero(model.num_dofs()), opt);
  opt.method = EigenMethod::kSparse;
  const ModalResult b = modal_analysis(model, Eigen::VectorXd::Zero(model.num_dofs()), opt);
  ASSERT_EQ(a.modes.size(), b.modes.size());
  for (std::size_t i = 0; i < a.modes.size(); ++i) {
    EXPECT_EQ(a.modes[i].kind, b.modes[i].kind);
    EXPECT_EQ(a.modes[i].kind_index, b.modes[i].kind_index);
    EXPECT_NEAR(a.modes[i].frequency_hz / b.modes[i].frequency_hz, 1.0, 1e-6);
  }
}

// Large meshes go through the sparse path (auto selects it above dense_limit). 200 elements reproduce the
// converged 40-element bending frequencies; at 1000 elements round-off grows like eps (L/h)^4 (the strain
// energy of a smooth mode is a small difference of O(EI/h^3) terms), about 1e-4 here, as in any double
// precision FE code, so the bound is looser there.
TEST(Modal, LargeModelsUseSparsePath) {
  ModalOptions opt;
  opt.modes = 8;
  const BeamModel reference(mr1_like(1000.0, 40), test::no_coriolis());
  const ModalResult b = modal_analysis(reference, Eigen::VectorXd::Zero(reference.num_dofs()), opt);
  for (int elements : {200, 1000}) {
    const BeamModel big(mr1_like(1000.0, elements), test::no_coriolis());
    const ModalResult a = modal_analysis(big, Eigen::VectorXd::Zero(big.num_dofs()), opt);
    ASSERT_EQ(a.status, Status::kSuccess);
    const double tol = elements == 200 ? 1e-6 : 1e-3;
    for (ModeKind k : {ModeKind::kFlap, ModeKind::kLag}) {
      EXPECT_NEAR(a.frequency_hz(k, 1) / b.frequency_hz(k, 1), 1.0, tol) << to_string(k) << " " << elements;
    }
    // Linear twist elements: torsion still converging at 40 elements (h^2), from above.
    EXPECT_LT(a.frequency_hz(ModeKind::kTorsion, 1), b.frequency_hz(ModeKind::kTorsion, 1));
  }
}

}  // namespace
}  // namespace rotor::structure
