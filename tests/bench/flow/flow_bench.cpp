// Benchmarks of the flow-solver issue: unsteady full-potential time steps of a transonic rotor.
//
// Case: NACA 0012 blade of aspect ratio 6 (r_root 1.2, r_tip 6 chords, like Caradonna-Tung), M_tip 0.877
// (Omega = 0.877 / 6), collective 8 deg (spec.twist), impulsive start from rest. AF step method, two
// sub-iterations, dt = 0.25 deg of azimuth (1440 steps per revolution, flow-methods.md 1.5). Base grid
// 97 x 16 x 32: the 96 chordwise nodes plus one, because a C grid needs an odd number of surface
// nodes (ni - 2 n_wake = 97 - 48 = 49).
//
// BM_RotorSteps/steps/threads/scale/motion/subits: `steps` time steps (1440 = one revolution; 60 for a
// quick run, per-step counters allow extrapolation) on 1 or 2 OpenMP threads, grid scale 1 (base), 2 (nk
// doubled) or 4 (nk and nj doubled); motion 0 hover on a fixed grid, 1 cyclic pitch (2 deg theta_1c)
// with the grid re-pitched and its metrics rebuilt every step; subits 2 AF sub-iterations per step, or 1
// (hover on the base grid: the setting of the shipped Caradonna-Tung hover cases, timed after an untimed
// quarter revolution with two). Counters: steps_per_s,
// gridpoint_steps_per_s, ns_per_gridpoint_step, s_per_rev (1440 x the mean step time), the
// PotentialSolver::phase_times() fractions (metrics, residual, sweeps, boundary), f_motion (grid
// deformation by the caller), f_other (the rest) and step_over_3sweeps: the mean step time over three
// bare tridiagonal sweeps (all xi-, eta- and zeta-lines, in the solver's line order) of the same array,
// timed in the same process on the same thread count. The cpu_* counters repeat the step time and the
// ratio in process CPU time (all threads), which other load on a shared machine does not inflate.
// BM_BareSweeps times those sweeps alone. ms_traffic_floor is the memory-traffic floor of a step with
// the same number of sub-iterations (TrafficFloor: the arrays any implementation must stream, plus the
// bare sweeps), floor_over_3sweeps its ratio to the bare sweeps and step_over_floor the step's to it;
// BM_TrafficFloor times the floor alone.
// Targets of the issue (reported, not asserted): one revolution < 20 s on one core, >= 1.7x on two
// threads, a full step within 4x of the three bare sweeps (below the floor with two sub-iterations).
//
// Quick run: bench_flow --benchmark_filter='BM_RotorSteps/steps:60/'  (both thread counts, all scales)
// On a shared machine: OMP_WAIT_POLICY=passive bench_flow ... (see thread_cpu_seconds()).
// One revolution: bench_flow
// --benchmark_filter='BM_RotorSteps/steps:1440/threads:1/scale:1/motion:0/subits:2'

#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <vector>

#include "rotor/flow/grid.hpp"
#include "rotor/flow/grid_motion.hpp"
#include "rotor/flow/potential_solver.hpp"

namespace rf = rotor::flow;

namespace {

constexpr double kMachTip = 0.877;
constexpr double kTipRadius = 6.0;
constexpr double kOmega = kMachTip / kTipRadius;
constexpr double kDegree = rf::kPi / 180.0;

struct GridSize {
  int ni, nj, nk;
};

GridSize grid_size(int scale) {
  switch (scale) {
    case 2:
      return {97, 16, 64};
    case 4:
      return {97, 32, 64};
    default:
      return {97, 16, 32};
  }
}

rf::Grid rotor_grid(const GridSize& n) {
  rf::BladeGridSpec spec;
  spec.section.ni = n.ni;
  spec.section.nj = n.nj;
  spec.section.n_wake = 24;
  spec.section.far_field = 10.0;
  spec.section.wall_spacing = 0.01;  // coarse normal spacing of the hover tests at nj 13-16
  spec.nk = n.nk;
  // Same spanwise proportions as the 32-station default (22 on the blade, 10 outboard).
  spec.nk_blade = n.nk * 22 / 32;
  spec.r_root = 1.2;
  spec.r_tip = kTipRadius;
  spec.r_outer = 9.0;
  spec.tip_spacing = 0.1 * 32.0 / n.nk;
  spec.twist = [](double) { return 8.0 * kDegree; };
  return rf::make_blade_grid(rf::naca4("0012"), spec);
}

rf::SolverOptions rotor_options(int subiterations) {
  rf::SolverOptions op;
  op.far_field = rf::FarFieldType::Characteristic;
  op.step_method = rf::StepMethod::AF;
  op.dt = 0.25 * kDegree / kOmega;  // 0.25 deg of azimuth in c / a_inf
  op.newton_iterations = subiterations;
  return op;
}

// Three bare Thomas sweeps (all i-lines, then j-lines, then k-lines) over an ni x nj x nk array in the
// layout of Grid::idx (ghost row j = -1 stored, not swept), with fixed diagonally dominant made-up
// coefficients. This is the floor a factored implicit step cannot go below: one AF sub-iteration
// is three such sweeps plus the coefficient assembly and the residual.
class BareSweeps {
 public:
  explicit BareSweeps(const GridSize& n) : n_(n) {
    const std::size_t size = static_cast<std::size_t>(n.ni) * (n.nj + 1) * n.nk;
    a_.resize(size);
    b_.resize(size);
    c_.resize(size);
    x_.resize(size);
    cp_.resize(size);
    dp_.resize(size);
    for (std::size_t m = 0; m < size; ++m) {
      a_[m] = -0.3 - 0.1 * std::sin(0.37 * m);
      c_[m] = -0.4 + 0.1 * std::cos(0.11 * m);
      b_[m] = 2.0 + 0.05 * std::sin(0.07 * m);  // |b| > |a| + |c|
      x_[m] = std::cos(0.013 * m);
    }
    x0_ = x_;
  }
  // Each run shrinks x (|T^-1| < 1): without a reset it decays into subnormals within a few hundred
  // runs, which are slow to compute with.
  void reset() { x_ = x0_; }
  std::size_t idx(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * (n_.nj + 1) + static_cast<std::size_t>(j + 1)) * n_.ni + i;
  }
  void run() {
    sweep(0);
    sweep(1);
    sweep(2);
  }
  const std::vector<double>& x() const { return x_; }

 private:
  // Thomas algorithm along direction d for every line, in the solver's order: the lines of a k plane
  // (xi, eta) or of half a j row (zeta) side by side, so the divisions of independent lines overlap;
  // tasks split across threads like the solver's sweeps.
  void sweep(int d) {
    const std::size_t s1 = n_.ni, s2 = static_cast<std::size_t>(n_.ni) * (n_.nj + 1);
    if (d == 2) {
      const int half = n_.ni / 2;
#pragma omp parallel for schedule(static)
      for (int t = 0; t < 2 * n_.nj; ++t) {
        const int i0 = t % 2 == 0 ? 0 : half;
        lines(idx(i0, t / 2, 0), t % 2 == 0 ? half : n_.ni - half, 1, s2, n_.nk);
      }
      return;
    }
#pragma omp parallel for schedule(static)
    for (int k = 0; k < n_.nk; ++k) {
      if (d == 1)
        lines(idx(0, 0, k), n_.ni, 1, s1, n_.nj);
      else
        lines(idx(0, 0, k), n_.nj, s1, 1, n_.ni);
    }
  }
  // `count` lines of `len` nodes: line l has the nodes base + l * lstep + m * s.
  void lines(std::size_t base, int count, std::size_t lstep, std::size_t s, int len) {
    for (int l = 0; l < count; ++l) {
      const std::size_t p = base + l * lstep;
      cp_[p] = c_[p] / b_[p];
      dp_[p] = x_[p] / b_[p];
    }
    for (int m = 1; m < len; ++m)
      for (int l = 0; l < count; ++l) {
        const std::size_t p = base + l * lstep + m * s, q = p - s;
        const double den = b_[p] - a_[p] * cp_[q];
        cp_[p] = c_[p] / den;
        dp_[p] = (x_[p] - a_[p] * dp_[q]) / den;
      }
    for (int l = 0; l < count; ++l) {
      const std::size_t p = base + l * lstep + (len - 1) * s;
      x_[p] = dp_[p];
    }
    for (int m = len - 2; m >= 0; --m)
      for (int l = 0; l < count; ++l) {
        const std::size_t p = base + l * lstep + m * s;
        x_[p] = dp_[p] - cp_[p] * x_[p + s];
      }
  }
  GridSize n_;
  std::vector<double> a_, b_, c_, x_, x0_, cp_, dp_;
};

// The memory-traffic floor of a hover time step with this discretisation: each per-node array that a
// sub-iteration must read from an earlier pass or step, and each it must leave for a later one, is
// streamed once (no arithmetic but a sum), as if every pass of the step were fused into one and its
// intermediates never left the cache; the three sweeps are the bare ones. Per sub-iteration: the
// residual reads Phi, Phi_n, the previous mass, the volume, the geometric volume, the three node area
// vectors, the frame velocity, the nine face flux coefficients, the three face volume fluxes and the
// frame divergence (30 doubles) and leaves the right-hand side, three face densities, three
// contravariant velocities and the sweep scale (8) for the sweeps; the update reads Phi and the
// correction and writes Phi. The end of the step reads Phi, Phi_n, the geometric volume, the area
// vectors and the frame velocity (15) and writes the density. Left out (so this is a lower bound): the
// arithmetic, the switch's exp and log1p, the boundary conditions, the sweeps' coefficient assembly
// and the metrics of a moving grid. A step time divided by this floor is how far the step is from the
// best any implementation storing double metrics could do on this machine.
class TrafficFloor {
 public:
  explicit TrafficFloor(const GridSize& n)
      : size_(static_cast<std::size_t>(n.ni) * (n.nj + 1) * n.nk), sweeps_(n) {
    for (auto& a : arrays_) a.assign(size_, 1.0);
  }
  void reset() { sweeps_.reset(); }
  void run(int subiterations) {
    for (int p = 0; p < subiterations; ++p) {
      stream(kResidualIn, kResidualInCount, kResidualOut, kResidualOutCount);
      sweeps_.run();
      stream(kUpdateIn, 2, kUpdateOut, 1);
    }
    stream(kDensityIn, kDensityInCount, kDensityOut, 1);
  }
  const double* data() const { return arrays_[kPhi].data(); }

 private:
  // array indices: single doubles, then the first of each group of three or nine
  enum : int {
    kPhi,
    kPhiN,
    kMassN,
    kVol,
    kVolGeo,
    kRhs,
    kScale,
    kRho,
    kDivFrame,
    kArea = 9,
    kVf = 18,
    kFaceCoef = 21,
    kFaceFlux = 30,
    kFaceRho = 33,
    kContra = 36,
    kCount = 39
  };
  static constexpr int kResidualInCount = 30, kResidualOutCount = 8, kDensityInCount = 15;
  static constexpr int kResidualIn[kResidualInCount] = {
      kPhi,          kPhiN,         kMassN,        kVol,          kVolGeo,       kDivFrame,
      kArea,         kArea + 1,     kArea + 2,     kArea + 3,     kArea + 4,     kArea + 5,
      kArea + 6,     kArea + 7,     kArea + 8,     kVf,           kVf + 1,       kVf + 2,
      kFaceCoef,     kFaceCoef + 1, kFaceCoef + 2, kFaceCoef + 3, kFaceCoef + 4, kFaceCoef + 5,
      kFaceCoef + 6, kFaceCoef + 7, kFaceCoef + 8, kFaceFlux,     kFaceFlux + 1, kFaceFlux + 2};
  static constexpr int kResidualOut[kResidualOutCount] = {kRhs,         kScale,  kFaceRho,    kFaceRho + 1,
                                                          kFaceRho + 2, kContra, kContra + 1, kContra + 2};
  static constexpr int kUpdateIn[2] = {kPhi, kRhs}, kUpdateOut[1] = {kPhi};
  static constexpr int kDensityIn[kDensityInCount] = {kPhi,      kPhiN,     kVolGeo,   kArea,     kArea + 1,
                                                      kArea + 2, kArea + 3, kArea + 4, kArea + 5, kArea + 6,
                                                      kArea + 7, kArea + 8, kVf,       kVf + 1,   kVf + 2};
  static constexpr int kDensityOut[1] = {kRho};

  // Blocks of the node range, each read array added into a cache-resident block sum (four arrays per
  // pass, so the loop is bound by memory, not by the sum's loads and stores), which every written
  // array receives. The blocks split over the threads like the solver's static plane blocks.
  void stream(const int* in, int nin, const int* out, int nout) {
    constexpr std::size_t kBlock = 512;
    const std::size_t blocks = (size_ + kBlock - 1) / kBlock;
#pragma omp parallel for schedule(static)
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      const std::size_t b = blk * kBlock, len = std::min(size_, b + kBlock) - b;
      double sum[kBlock] = {};
      int a = 0;
      for (; a + 4 <= nin; a += 4) {
        const double *p = arrays_[in[a]].data() + b, *q = arrays_[in[a + 1]].data() + b;
        const double *u = arrays_[in[a + 2]].data() + b, *v = arrays_[in[a + 3]].data() + b;
        for (std::size_t i = 0; i < len; ++i) sum[i] += (p[i] + q[i]) + (u[i] + v[i]);
      }
      for (; a < nin; ++a) {
        const double* p = arrays_[in[a]].data() + b;
        for (std::size_t i = 0; i < len; ++i) sum[i] += p[i];
      }
      for (int o = 0; o < nout; ++o) {
        double* w = arrays_[out[o]].data() + b;
        for (std::size_t i = 0; i < len; ++i) w[i] = 1e-3 * sum[i];  // bounded: values stay near 1
      }
    }
  }
  std::size_t size_;
  BareSweeps sweeps_;
  std::vector<double> arrays_[kCount];
};

// CPU time of the whole process (all threads) [s]. On a shared machine the wall time includes the time
// other processes held the cores; on one thread the CPU time is what the step costs on an idle core.
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// CPU time of the calling (main) thread [s]. With OMP_WAIT_POLICY=passive the main thread burns no CPU
// while it waits at a barrier, so on a machine whose second core is busy with other work its CPU time
// approximates the wall time the step would take with both cores free: cpu_ms_per_step on one thread
// over main_cpu_ms_per_step on two is then an estimate of the two-thread speed-up (an upper bound).
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Cyclic pitch theta = theta_1c cos psi (2 deg) at the azimuth of step m: the blade grid re-pitched by
// shearing, as the rotor-flow driver does. Returns the seconds spent deforming the grid (outside the
// solver's phases; the solver's metrics update is in its "metrics" phase).
double repitch(rf::PotentialSolver& s, const rf::Grid& grid, const std::vector<double>& weights, int m) {
  const auto t0 = std::chrono::steady_clock::now();
  rf::BladeMotion motion;
  motion.pitch = 2.0 * kDegree * std::cos(m * 0.25 * kDegree);
  const std::vector<rf::Vec3> x = rf::deformed_positions(grid, motion, weights);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.set_grid_positions(x);
  return seconds;
}

struct SweepTimes {
  double wall = 0, cpu = 0;  // medians over the repetitions [s]
};

// Median wall and CPU time of `reps` runs of `run` (after one untimed run that touches the pages
// and warms the caches), each after `reset`.
template <class Reset, class Run, class Data>
SweepTimes median_seconds(int reps, Reset reset, Run run, Data data) {
  run();
  std::vector<double> wall(reps), cpu(reps);
  for (int m = 0; m < reps; ++m) {
    reset();
    const double c0 = process_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    run();
    wall[m] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu[m] = process_cpu_seconds() - c0;
    benchmark::DoNotOptimize(data());
  }
  std::nth_element(wall.begin(), wall.begin() + reps / 2, wall.end());
  std::nth_element(cpu.begin(), cpu.begin() + reps / 2, cpu.end());
  return {wall[reps / 2], cpu[reps / 2]};
}

SweepTimes bare_sweeps_seconds(const GridSize& n, int reps) {
  BareSweeps bs(n);
  return median_seconds(
      reps, [&] { bs.reset(); }, [&] { bs.run(); }, [&] { return bs.x().data(); });
}

SweepTimes traffic_floor_seconds(const GridSize& n, int subiterations, int reps) {
  TrafficFloor tf(n);
  return median_seconds(
      reps, [&] { tf.reset(); }, [&] { tf.run(subiterations); }, [&] { return tf.data(); });
}

void BM_RotorSteps(benchmark::State& state) {
  const int steps = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const GridSize n = grid_size(static_cast<int>(state.range(2)));
  const bool cyclic = state.range(3) != 0;
  const int subiterations = static_cast<int>(state.range(4));
  omp_set_num_threads(threads);
  const double points = static_cast<double>(n.ni) * n.nj * n.nk;
  rf::FrameMotion hover;
  hover.omega = kOmega;
  double step_seconds = 0, step_cpu = 0, main_cpu = 0, motion_seconds = 0;
  rf::PhaseTimes pt;
  int failed_at = -1;
  for (auto _ : state) {
    state.PauseTiming();
    const rf::Grid grid = rotor_grid(n);
    const std::vector<double> weights = rf::shearing_weights(grid);
    rf::PotentialSolver s(grid, hover, rotor_options(std::max(subiterations, 2)));
    // One AF pass per step does not survive the impulsive start: a quarter revolution with two first,
    // untimed (the shipped hover cases reach full speed over a 90 deg spin-up for the same reason).
    if (subiterations < 2)
      for (int m = 0; m < 360; ++m) s.step();
    s.options().newton_iterations = subiterations;
    s.reset_phase_times();  // count the stepping only, not the set-up metrics
    state.ResumeTiming();
    const double c0 = process_cpu_seconds(), m0 = thread_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    for (int m = 0; m < steps; ++m) {
      if (cyclic) motion_seconds += repitch(s, grid, weights, m + 1);
      const rf::SolveStatus st = s.step();
      // The AF sub-iterations do not converge to newton_drop yet (NotConverged is a completed step);
      // NonFinite / Diverged mean the step was rolled back and the rest would time nothing real.
      if (st == rf::SolveStatus::NonFinite || st == rf::SolveStatus::Diverged) {
        failed_at = m;
        break;
      }
    }
    step_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    step_cpu = process_cpu_seconds() - c0;
    main_cpu = thread_cpu_seconds() - m0;
    pt = s.phase_times();
    benchmark::DoNotOptimize(s.phi().data());
  }
  if (failed_at >= 0) {
    state.SkipWithError("step() failed (NonFinite or Diverged)");
    state.counters["failed_at_step"] = failed_at;
    return;
  }
  const double per_step = step_seconds / steps;
  const SweepTimes sweeps3 = bare_sweeps_seconds(n, 21);
  const SweepTimes floor = traffic_floor_seconds(n, subiterations, 21);
  state.counters["threads"] = threads;
  state.counters["gridpoints"] = points;
  state.counters["ms_per_step"] = 1e3 * per_step;
  state.counters["s_per_rev"] = 1440.0 * per_step;
  state.counters["steps_per_s"] = 1.0 / per_step;
  state.counters["gridpoint_steps_per_s"] = points / per_step;
  state.counters["ns_per_gridpoint_step"] = 1e9 * per_step / points;
  state.counters["sweeps_calls_per_step"] = static_cast<double>(pt.sweeps_calls) / std::max(pt.steps, 1);
  const double total = std::max(step_seconds, 1e-300);
  state.counters["f_metrics"] = pt.metrics / total;
  state.counters["f_residual"] = pt.residual / total;
  state.counters["f_sweeps"] = pt.sweeps / total;
  state.counters["f_boundary"] = pt.boundary / total;
  state.counters["f_motion"] = motion_seconds / total;
  state.counters["f_other"] =
      1.0 - (pt.metrics + pt.residual + pt.sweeps + pt.boundary + motion_seconds) / total;
  state.counters["ms_3_bare_sweeps"] = 1e3 * sweeps3.wall;
  state.counters["step_over_3sweeps"] = per_step / sweeps3.wall;
  state.counters["ms_traffic_floor"] = 1e3 * floor.wall;
  state.counters["floor_over_3sweeps"] = floor.wall / sweeps3.wall;
  state.counters["step_over_floor"] = per_step / floor.wall;
  // Process CPU time (all threads): robust against other load on the machine; on one thread it is the
  // idle-core cost, on two threads the sum over both.
  state.counters["cpu_ms_per_step"] = 1e3 * step_cpu / steps;
  state.counters["cpu_s_per_rev"] = 1440.0 * step_cpu / steps;
  state.counters["cpu_step_over_3sweeps"] = (step_cpu / steps) / sweeps3.cpu;
  state.counters["main_cpu_ms_per_step"] = 1e3 * main_cpu / steps;
}
// motion 0: hover on a fixed grid; 1: cyclic pitch, the grid re-pitched every step (what forward flight
// and the coupled runs cost: new metrics each step), on the reference grid only. subits: AF sub-iterations
// per step, 2 (time-accurate forward flight, the benchmark) or 1 (the shipped Caradonna-Tung
// hover cases, marched to their steady state), the latter for the hover on the reference grid.
void rotor_step_args(benchmark::internal::Benchmark* b) {
  for (int steps : {60, 1440})
    for (int threads : {1, 2}) {
      for (int scale : {1, 2, 4}) b->Args({steps, threads, scale, 0, 2});
      b->Args({steps, threads, 1, 1, 2});
      b->Args({steps, threads, 1, 0, 1});
    }
}
BENCHMARK(BM_RotorSteps)
    ->ArgNames({"steps", "threads", "scale", "motion", "subits"})
    ->Apply(rotor_step_args)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

void BM_BareSweeps(benchmark::State& state) {
  const GridSize n = grid_size(static_cast<int>(state.range(1)));
  omp_set_num_threads(static_cast<int>(state.range(0)));
  BareSweeps bs(n);
  for (auto _ : state) {
    state.PauseTiming();
    bs.reset();
    state.ResumeTiming();
    bs.run();
    benchmark::DoNotOptimize(bs.x().data());
  }
  const double points = static_cast<double>(n.ni) * n.nj * n.nk;
  // Grid points swept (three times each) per second; the time per point is its inverse.
  state.counters["gridpoints_per_s"] =
      benchmark::Counter(points, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BareSweeps)
    ->ArgNames({"threads", "scale"})
    ->ArgsProduct({{1, 2}, {1, 2, 4}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The traffic floor of a step (TrafficFloor) and its ratio to the three bare sweeps, measured
// together: the bound the 4x target sits against.
void BM_TrafficFloor(benchmark::State& state) {
  const GridSize n = grid_size(1);
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const int subiterations = static_cast<int>(state.range(1));
  TrafficFloor tf(n);
  for (auto _ : state) {
    state.PauseTiming();
    tf.reset();
    state.ResumeTiming();
    tf.run(subiterations);
    benchmark::DoNotOptimize(tf.data());
  }
  const SweepTimes sweeps3 = bare_sweeps_seconds(n, 21);
  const SweepTimes floor = traffic_floor_seconds(n, subiterations, 21);
  state.counters["ms_3_bare_sweeps"] = 1e3 * sweeps3.wall;
  state.counters["ms_traffic_floor"] = 1e3 * floor.wall;
  state.counters["floor_over_3sweeps"] = floor.wall / sweeps3.wall;
}
BENCHMARK(BM_TrafficFloor)
    ->ArgNames({"threads", "subits"})
    ->ArgsProduct({{1, 2}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
