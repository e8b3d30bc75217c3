// Benchmarks of the issue: one Newmark step, and a full modal sweep (21 rpm points, equilibrium + modes),
// for 8, 50, 200 and 1000 elements of the MR-1 blade. Targets: 8 elements < 20 us per step, 1000 elements
// < 1 ms per step, sweep cost linear in the element count.

#include <benchmark/benchmark.h>

#include <numbers>

#include "rotor/structure/damping.hpp"
#include "rotor/structure/equilibrium.hpp"
#include "rotor/structure/modal.hpp"
#include "rotor/structure/newmark.hpp"
#include "../../unit/structure/test_support.hpp"

namespace rs = rotor::structure;

namespace {

rs::BladeDefinition mr1(int elements, double rpm) {
  auto d = rotor::structure::test::mr1_blade(rpm, elements);
  d.collective = 5.0 * std::numbers::pi / 180.0;
  return d;
}

// Operator of the coupled run: Rayleigh damping (1 % at flap 1 and torsion 1) plus Coriolis, so K_eff is
// unsymmetric and goes through sparse LU; one step per iteration, dt = 1 deg of azimuth at 1000 rpm.
void BM_NewmarkStep(benchmark::State& state) {
  const rs::BeamModel model(mr1(static_cast<int>(state.range(0)), 1000.0));
  const rs::EquilibriumResult eq = rs::solve_equilibrium(model);
  const rs::StructuralMatrices m = model.assemble(eq.q);
  const Eigen::SparseMatrix<double> c =
      rs::rayleigh_matrix(rs::rayleigh_from_modal(2 * 3.1416 * 19.7, 0.01, 2 * 3.1416 * 46.6, 0.01), m.mass,
                          m.stiffness) +
      m.gyroscopic;
  const double dt = (2.0 * std::numbers::pi / model.rotor_speed()) / 360.0;
  const rs::Newmark nm(m.mass, c, m.stiffness, dt);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(model.num_free_dofs());
  rs::NewmarkState s = nm.initial_state(load, load, load);
  int i = 0;
  for (auto _ : state) {
    load.setConstant(1e-3 * (++i % 7));
    nm.step(s, load);
    benchmark::DoNotOptimize(s.q.data());
  }
  state.counters["dofs"] = model.num_free_dofs();
}
BENCHMARK(BM_NewmarkStep)->Arg(8)->Arg(50)->Arg(200)->Arg(1000)->Unit(benchmark::kMicrosecond);

// rotor-modes workload: 21 rpm points from 0 to 1000, equilibrium then 10 modes (sparse shift-invert),
// without Coriolis (arg 1 = 0) or with it (arg 1 = 1: gyroscopic Arnoldi).
void BM_ModalSweep(benchmark::State& state) {
  const int elements = static_cast<int>(state.range(0));
  rs::PhysicsOptions ph;
  ph.coriolis = state.range(1) != 0;
  rs::ModalOptions opt;
  opt.modes = 10;
  opt.method = rs::EigenMethod::kSparse;
  for (auto _ : state) {
    for (int k = 0; k <= 20; ++k) {
      const rs::BeamModel model(mr1(elements, 50.0 * k), ph);
      const rs::EquilibriumResult eq = rs::solve_equilibrium(model);
      const rs::ModalResult r = rs::modal_analysis(model, eq.q, opt);
      benchmark::DoNotOptimize(r.modes.data());
    }
  }
}
BENCHMARK(BM_ModalSweep)->ArgsProduct({{8, 50, 200, 1000}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace
