// Benchmarks of the rotor-aerodynamics issue (issue 5), on rotor-flow's own march (flow_run.hpp):
//   BM_HoverConverged   wall time to a converged hover solution of the 2500 rpm Caradonna-Tung case on its
//                       reference grid (97 x 16 x 32 with the odd chordwise count, 0.25 deg steps):
//                       /bem: cases/caradonna_tung_8deg_2500rpm.pbtxt (BEM inflow), spin-up, then AF steps
//                       until the thrust settles (the driver's stop test); /measured_wake:
//                       cases/caradonna_tung_8deg_2500rpm_measured_wake.pbtxt (the configuration that meets
//                       the validation gates), the same until the prescribed-wake loop has settled too.
//                       Counters: steps, azimuth_deg marched, s_per_step, ct.
//   BM_ForwardRevolution  one forward-flight revolution (1440 steps of 0.25 deg) of the MR-1 model rotor,
//                       cases/mr1_forward.pbtxt (rigid blade: rotor-flow ignores the structure section;
//                       mu 0.25, M_tip 0.60, 97 x 16 x 32): the hover start is marched untimed in every
//                       iteration, then the revolution is timed. Counters: s_per_rev, s_per_step, ct
//                       (revolution average).
// Threads: /threads:N runs on N OpenMP threads. Run files go to a temporary folder (bench_flow_driver/).
// Quick check: bench_flow_driver --benchmark_filter=BM_ForwardRevolution/threads:1 --benchmark_min_time=0.01
// (one iteration; each case takes tens of seconds to minutes on one core).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "flow_case.hpp"
#include "flow_run.hpp"

namespace fs = std::filesystem;
namespace fd = rotor::flow_driver;

namespace {

const fs::path kSource = ROTOR_SOURCE_DIR;

/// The case as rotor-flow reads it (flow participant only: the structure section is not needed).
fd::RotorSetup setup_of(const char* case_file) {
  const rotor::config::Usage flow_only{false, true, false, false};
  const auto c = rotor::config::load_case_file((kSource / "cases" / case_file).string(), &flow_only);
  if (!c.ok()) throw std::runtime_error(rotor::config::format_problems(c.problems));
  if (auto p = fd::driver_problems(*c.value); !p.empty())
    throw std::runtime_error(rotor::config::format_problems(p));
  return fd::rotor_setup(*c.value);
}

fs::path out_dir(const char* name) {
  const fs::path p = fs::temp_directory_path() / "bench_flow_driver" / name;
  fs::create_directories(p);
  return p;
}

double ct_of(const fd::RotorSetup& r, const fd::Outcome& o) {
  const double v = r.omega_rad_s * r.radius_m;
  return r.blades * o.blade.thrust / (r.rho_inf * std::numbers::pi * r.radius_m * r.radius_m * v * v);
}

/// Every benchmark here: /threads:1 and /threads:2, in seconds of wall time.
void on_one_and_two_threads(benchmark::internal::Benchmark* b) {
  b->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime();
}

void BM_HoverConverged(benchmark::State& state, const char* case_file) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const fd::RotorSetup r = setup_of(case_file);
  const std::atomic<bool> stop{false};
  fd::Outcome o;
  for (auto _ : state) {
    fd::RotorRun run(r, out_dir("hover"));
    run.hover(stop);
    o = run.finish();
  }
  if (o.failed()) state.SkipWithError(("hover failed: " + o.stop_reason).c_str());
  state.counters["steps"] = o.steps;
  state.counters["azimuth_deg"] = fd::blade_azimuth(r, o.solver->time()) * 180.0 / std::numbers::pi;
  state.counters["s_per_step"] = benchmark::Counter(
      o.steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["ct"] = ct_of(r, o);
  state.SetLabel(o.stop_reason);
}
BENCHMARK_CAPTURE(BM_HoverConverged, bem, "caradonna_tung_8deg_2500rpm.pbtxt")->Apply(on_one_and_two_threads);
BENCHMARK_CAPTURE(BM_HoverConverged, measured_wake, "caradonna_tung_8deg_2500rpm_measured_wake.pbtxt")
    ->Apply(on_one_and_two_threads);

void BM_ForwardRevolution(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const fd::RotorSetup r = setup_of("mr1_forward.pbtxt");
  const std::atomic<bool> stop{false};
  fd::Outcome o;
  int revolution_steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fd::RotorRun run(r, out_dir("forward"));
    run.hover(stop);
    const int before = run.outcome().steps;
    state.ResumeTiming();
    run.forward(stop);
    state.PauseTiming();
    o = run.finish();
    revolution_steps = o.steps - before;
    state.ResumeTiming();
  }
  if (o.failed()) state.SkipWithError(("forward flight failed: " + o.stop_reason).c_str());
  state.counters["s_per_rev"] =
      benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["s_per_step"] = benchmark::Counter(
      revolution_steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["ct"] = ct_of(r, o);
  state.SetLabel(o.stop_reason);
}
BENCHMARK(BM_ForwardRevolution)->Apply(on_one_and_two_threads);

}  // namespace
