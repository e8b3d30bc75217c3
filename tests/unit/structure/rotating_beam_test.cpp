// Exact and tabulated tests T1..T7 of structure-physics.md section 2.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rotor/structure/equilibrium.hpp"
#include "test_support.hpp"

namespace rotor::structure {
namespace {

using test::no_coriolis;
using test::rel_err;
using test::unit_blade;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double omega_bar(const ModalResult& r, ModeKind kind, int index) {
  return kTwoPi * r.frequency_hz(kind, index);
}

// T1: non-rotating cantilever, omega_bar = (beta L)^2; the Hermite element converges from above.
TEST(RotatingBeam, T1NonRotatingCantileverFlap) {
  const BeamModel model(unit_blade(0.0, 0.0, 20, 30.0), no_coriolis());
  const ModalResult r = test::modes_about_undeformed(model);
  ASSERT_EQ(r.status, Status::kSuccess);
  const double exact[3] = {std::pow(1.87510407, 2), std::pow(4.69409113, 2), std::pow(7.85475744, 2)};
  for (int i = 0; i < 3; ++i) {
    const double w = omega_bar(r, ModeKind::kFlap, i + 1);
    EXPECT_LT(rel_err(w, exact[i]), i < 2 ? 1e-5 : 3e-5) << "flap " << i + 1 << ": " << w;
    EXPECT_GE(w, exact[i] * (1 - 1e-9)) << "consistent-mass Hermite FE is an upper bound";
  }
}

// Hermite cubics with consistent mass: eigenvalue error O(h^4).
TEST(RotatingBeam, T1FlapFrequencyConvergesAtFourthOrder) {
  const double exact = std::pow(7.85475744, 2);
  double err[2];
  for (int k = 0; k < 2; ++k) {
    const BeamModel model(unit_blade(0.0, 0.0, 6 << k, 30.0), no_coriolis());
    err[k] = rel_err(omega_bar(test::modes_about_undeformed(model), ModeKind::kFlap, 3), exact);
  }
  EXPECT_NEAR(test::observed_order(err[0], err[1], 2.0), 4.0, 0.3) << err[0] << " " << err[1];
}

// T1: uniform torsion, omega_n = (2n - 1)(pi/2) sqrt(GJ / (I_p L^2)); linear twist elements converge as h^2.
TEST(RotatingBeam, T1UniformTorsionConvergesAtSecondOrder) {
  double err[2];
  const int meshes[2] = {20, 40};
  for (int k = 0; k < 2; ++k) {
    BladeDefinition d = unit_blade(0.0, 0.0, meshes[k], 1.0);
    d.sections.sections[0].ei_flap = d.sections.sections[0].ei_lag = 1e4;  // bending far above torsion 1
    d.sections.sections[0].gj = 1e-2;
    const BeamModel model(d, no_coriolis());
    const ModalResult r = test::modes_about_undeformed(model, 12);
    const double ip = d.sections.sections[0].polar_inertia();
    const double exact1 = 0.5 * std::numbers::pi * std::sqrt(1e-2 / ip);
    const double exact2 = 3.0 * exact1;
    EXPECT_LT(rel_err(omega_bar(r, ModeKind::kTorsion, 2), exact2), 1e-2);
    err[k] = rel_err(omega_bar(r, ModeKind::kTorsion, 1), exact1);
  }
  EXPECT_LT(err[1], 2e-4);
  EXPECT_NEAR(test::observed_order(err[0], err[1], 2.0), 2.0, 0.1);
}

// T2: every row of rotating_cantilever_flap.csv, 20 elements, 1e-3 relative.
TEST(RotatingBeam, T2RotatingCantileverMatchesLiteratureTable) {
  const auto rows = test::read_csv(test::shared("data/structure/rotating_cantilever_flap.csv"));
  ASSERT_EQ(rows.size(), 13u);
  for (const auto& row : rows) {
    const double lambda = std::stod(row[0]);
    // Lag kept stiff (EI_lag = 400) so its modes do not crowd the flap ones; it does not couple at zero
    // pitch.
    const BeamModel model(unit_blade(0.0, lambda, 20, 400.0), no_coriolis());
    const ModalResult r = test::modes_about_undeformed(model);
    ASSERT_EQ(r.status, Status::kSuccess);
    for (int i = 1; i <= 3; ++i) {
      const double ref = std::stod(row[i]);
      EXPECT_LT(rel_err(omega_bar(r, ModeKind::kFlap, i), ref), 1e-3)
          << "lambda " << lambda << " flap " << i << ": " << omega_bar(r, ModeKind::kFlap, i) << " vs "
          << ref;
    }
  }
}

// T4: Southwell coefficients K_n(delta), omega^2 = omega0^2 + K lambda^2 as lambda -> 0 (Richardson on two
// small lambda removes the lambda^4 term).
TEST(RotatingBeam, T4SouthwellCoefficientsAreLinearInHubOffset) {
  for (double delta : {0.0, 0.5, 1.0}) {
    auto w2 = [&](double lambda, int mode) {
      const BeamModel model(unit_blade(delta, lambda, 30, 400.0), no_coriolis());
      return std::pow(omega_bar(test::modes_about_undeformed(model), ModeKind::kFlap, mode), 2);
    };
    const double ref[3] = {1.1933 + 1.5709 * delta, 6.4782 + 8.6471 * delta, 17.860 + 24.952 * delta};
    for (int mode = 1; mode <= 3; ++mode) {
      const double w0 = w2(0.0, mode);
      const double k1 = (w2(0.2, mode) - w0) / 0.04, k2 = (w2(0.4, mode) - w0) / 0.16;
      const double k = (4.0 * k1 - k2) / 3.0;
      EXPECT_LT(rel_err(k, ref[mode - 1]), 2e-4) << "delta " << delta << " mode " << mode << ": K = " << k;
    }
  }
}

// T5: equal EI in flap and lag: omega_lag^2 = omega_flap^2 - Omega^2 mode by mode, at any mesh. A code that
// stiffens lag like flap fails this.
TEST(RotatingBeam, T5LagIdentityAndTable) {
  const double lambdas[7] = {1, 2, 4, 6, 8, 10, 12};
  const double lag1[7] = {3.5432, 3.6218, 3.8977, 4.2632, 4.6572, 5.0490, 5.4271};
  for (int j = 0; j < 7; ++j) {
    const double lambda = lambdas[j];
    for (int elements : {8, 20}) {
      const BeamModel model(unit_blade(0.0, lambda, elements, 1.0), no_coriolis());
      const ModalResult r = test::modes_about_undeformed(model, 14);
      ASSERT_EQ(r.status, Status::kSuccess);
      for (int mode = 1; mode <= 3; ++mode) {
        const double wf = omega_bar(r, ModeKind::kFlap, mode), wl = omega_bar(r, ModeKind::kLag, mode);
        EXPECT_NEAR(wl * wl, wf * wf - lambda * lambda, 1e-8 * wf * wf)
            << "lambda " << lambda << " mode " << mode << " elements " << elements;
      }
      if (elements == 20) {
        EXPECT_NEAR(omega_bar(r, ModeKind::kLag, 1), lag1[j], 1.5e-4) << "lambda " << lambda;
      }
    }
  }
}

// T5 negative control: without the in-plane softening lag stiffens exactly like flap (the seed's error).
TEST(RotatingBeam, T5FailsWithoutInPlaneSoftening) {
  PhysicsOptions seed = no_coriolis();
  seed.inplane_softening = false;
  const BeamModel model(unit_blade(0.0, 6.0, 20, 1.0), seed);
  const ModalResult r = test::modes_about_undeformed(model, 14);
  const double wf = omega_bar(r, ModeKind::kFlap, 1), wl = omega_bar(r, ModeKind::kLag, 1);
  EXPECT_NEAR(wl, wf, 1e-6 * wf);
  EXPECT_GT(wl * wl - (wf * wf - 36.0), 35.0);
}

// T6: pinned (articulated) root. At zero offset flap1 = Omega and lag1 = 0 exactly for any EI.
TEST(RotatingBeam, T6PinnedRootZeroOffset) {
  for (double lambda : {2.0, 5.0, 10.0}) {
    BladeDefinition d = unit_blade(0.0, lambda, 20, 3.0);
    d.root = RootCondition::hinged();
    const BeamModel model(d, no_coriolis());
    const ModalResult r = test::modes_about_undeformed(model, 12);
    ASSERT_EQ(r.status, Status::kSuccess);
    EXPECT_NEAR(omega_bar(r, ModeKind::kFlap, 1) / lambda, 1.0, 1e-7) << "lambda " << lambda;
    EXPECT_LT(std::abs(omega_bar(r, ModeKind::kLag, 1)) / lambda, 1e-4) << "lambda " << lambda;
  }
}

// T6: with hinge offset delta, nu_F^2 ~ 1 + 1.5 delta, nu_L^2 ~ 1.5 delta (elastic values at lambda = 10).
TEST(RotatingBeam, T6PinnedRootWithOffset) {
  const double deltas[2] = {0.05, 0.10}, nu_f2[2] = {1.0749, 1.1495}, nu_l2[2] = {0.0749, 0.1495};
  for (int j = 0; j < 2; ++j) {
    BladeDefinition d = unit_blade(deltas[j], 10.0, 20, 1.0);
    d.root = RootCondition::hinged();
    const BeamModel model(d, no_coriolis());
    const ModalResult r = test::modes_about_undeformed(model, 12);
    EXPECT_NEAR(std::pow(omega_bar(r, ModeKind::kFlap, 1) / 10.0, 2), nu_f2[j], 2e-4);
    EXPECT_NEAR(std::pow(omega_bar(r, ModeKind::kLag, 1) / 10.0, 2), nu_l2[j], 2e-4);
  }
}

// Hinge springs on a (nearly) rigid articulated blade at zero offset: nu^2 = 1 + K_beta / (I_b Omega^2) in
// flap and nu^2 = K_zeta / (I_b Omega^2) in lag, I_b = m L^3 / 3 about the hinge.
TEST(RotatingBeam, HingeSpringsStiffenRigidBladeModes) {
  const double lambda = 5.0, ib = 1.0 / 3.0;
  BladeDefinition d = unit_blade(0.0, lambda, 8, 1e5);
  d.sections.sections[0].ei_flap = 1e5;
  d.root = RootCondition::hinged(0.5 * ib * lambda * lambda, 0.3 * ib * lambda * lambda);
  const BeamModel model(d, no_coriolis());
  const ModalResult r = test::modes_about_undeformed(model, 8);
  EXPECT_NEAR(std::pow(omega_bar(r, ModeKind::kFlap, 1) / lambda, 2), 1.5, 1e-4);
  EXPECT_NEAR(std::pow(omega_bar(r, ModeKind::kLag, 1) / lambda, 2), 0.3, 1e-4);
}

// T7: propeller moment shifts every torsion mode by Omega^2 cos 2theta (km2^2 - km1^2)/(km1^2 + km2^2).
TEST(RotatingBeam, T7PropellerMomentShiftsTorsion) {
  auto blade = [](double omega, double pitch) {
    BladeDefinition d = unit_blade(0.2, omega, 16, 1.0);
    auto& p = d.sections.sections[0];
    p.ei_flap = p.ei_lag = 1e3;
    p.gj = 5e-2;
    p.km1 = 0.01;
    p.km2 = 0.06;
    d.collective = pitch;
    return d;
  };
  // Shift-invert: the dense solver's eigenvalues carry eps ||K|| / ||M|| ~ 1e-8 relative here.
  auto modes = [](const BeamModel& model) {
    ModalOptions opt;
    opt.modes = 14;
    opt.method = EigenMethod::kSparse;
    return modal_analysis(model, Eigen::VectorXd::Zero(model.num_dofs()), opt);
  };
  for (double pitch : {0.0, 10.0 * std::numbers::pi / 180.0, 0.6}) {
    const ModalResult r0 = modes(BeamModel(blade(0.0, pitch), no_coriolis()));
    const double omega = 8.0;
    const ModalResult r = modes(BeamModel(blade(omega, pitch), no_coriolis()));
    ASSERT_EQ(r.status, Status::kSuccess);
    const SectionProperties p = blade(0.0, 0.0).sections.sections[0];
    const double shift = omega * omega * std::cos(2 * pitch) * (p.km2 * p.km2 - p.km1 * p.km1) /
                         (p.km1 * p.km1 + p.km2 * p.km2);
    for (int mode = 1; mode <= 2; ++mode) {
      const double w0 = omega_bar(r0, ModeKind::kTorsion, mode), w = omega_bar(r, ModeKind::kTorsion, mode);
      EXPECT_NEAR(w * w, w0 * w0 + shift, 1e-8 * w * w) << "pitch " << pitch << " mode " << mode;
    }
  }
}

// T7 steady part: at positive pitch the propeller moment twists a soft blade nose down. Uniform blade:
// GJ phi'' - k phi = -m_x with k = m Omega^2 dk2 cos 2theta, m_x = -1/2 m Omega^2 dk2 sin 2theta, clamped
// root and free tip, so phi_tip = (m_x / k)(1 - 1 / cosh(a L)), a = sqrt(k / GJ).
TEST(RotatingBeam, T7SteadyPropellerMomentTwistsNoseDown) {
  BladeDefinition d = unit_blade(0.2, 8.0, 16, 1.0);
  auto& p = d.sections.sections[0];
  p.ei_flap = p.ei_lag = 1e3;
  p.gj = 0.5;
  p.km1 = 0.01;
  p.km2 = 0.06;
  d.collective = 0.1;
  const BeamModel model(d, no_coriolis());
  const EquilibriumResult eq = solve_equilibrium(model);
  ASSERT_EQ(eq.status, Status::kSuccess) << eq.message;
  const double tip_twist = eq.q[dof_index(model.num_nodes() - 1, kThetaX)];
  const double dk2 = p.km2 * p.km2 - p.km1 * p.km1;
  const double k = 64.0 * dk2 * std::cos(0.2), mx = -0.5 * 64.0 * dk2 * std::sin(0.2);
  const double exact = mx / k * (1.0 - 1.0 / std::cosh(std::sqrt(k / p.gj)));
  EXPECT_LT(tip_twist, 0.0);
  EXPECT_NEAR(tip_twist / exact, 1.0, 2e-3) << tip_twist << " vs " << exact;
}

}  // namespace
}  // namespace rotor::structure
