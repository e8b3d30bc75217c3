#pragma once
// Conservative full-potential solver on a structured (moving) grid: the numerical core.
//
// Equation (non-dimensional, blade-fixed frame, absolute potential Phi, see flow-methods.md 1.2):
//   d/dtau(rho/J) + sum_k d/dxi_k (rho U_k / J) = 0,   U_k = grad(xi_k) . (grad Phi - V_f - xdot_g)
//   rho = {1 - (g-1) [Phi_t + |q|^2/2 - |V_f|^2/2]}^(1/(g-1)),  q = grad Phi - V_f,
//   Phi_t = Phi_tau - xdot_g . grad Phi
// V_f = V_hub + Omega z x r is the velocity of the blade frame relative to still air; xdot_g is the grid
// velocity relative to the blade frame (deformation, prescribed motion).
//
// Discretisation: node-based, fluxes at half points with metrics from averaged central differences
// (exact discrete metric identity in 2-D); a frame-velocity divergence correction and a geometric
// conservation law volume make Phi = 0, rho = 1 an exact discrete solution on any moving grid.
// Holst-Ballhaus artificial density switched on the RELATIVE Mach number. Time-linearised density,
// approximate factorisation (xi, eta [, zeta] tridiagonal sweeps) with upwinded convective terms, Newton
// sub-iterations on the unfactored residual N (BDF1 or BDF2), Anderson-accelerated. In 2-D the implicit
// step is by default solved by Newton instead (StepMethod::Newton: coloured FD Jacobian, sparse LU,
// re-used across steps), which converges at any dt. Steady mode: 2-D Newton with pseudo-transient
// continuation, or the AF factors with cycled pseudo time steps.
// 3-D: C-H blade grids (root plane dPhi/dr = 0, far field on the outer radial plane, tip-slit fold with
// a zero-volume flux balance); each cut point has one equation (mean of its two storage nodes'
// balances), so the AF sub-iterations converge on lifting blades (measured: 8 deg hover, ||N|| down
// 3e-5 in 48 Anderson-accelerated sweeps; 7e-7 with implicit_cut). The Kutta circulation is explicit:
// held within a step's sweeps (SolverOptions::kutta_update); steps beyond dt ~ 0.2-0.25 c/a_inf diverge on
// the reference grid (docs/status.md: the trailing-edge pair near the tip and the tip-slit fold region, where
// the sub-iterations barely converge).
//
// Call sequence:
//   PotentialSolver s(grid, frame, options);
//   (optionally set Phi on Fixed boundaries via phi(), then refresh())
//   steady:   s.solve_steady(max_iter, tol, &history)
//   unsteady: per step: [s.set_frame(...)] [s.set_grid_positions(x_next)] s.step(&history)
#include <memory>
#include <utility>
#include <vector>

#include "rotor/flow/anderson.hpp"
#include "rotor/flow/grid.hpp"
#include "rotor/flow/node_array.hpp"
#include "rotor/flow/types.hpp"

namespace rotor::flow {

/// Rigid motion of the blade frame relative to still air (non-dimensional).
struct FrameMotion {
  Vec3 hub_velocity{};  ///< velocity of the frame origin, in frame axes
  double omega = 0.0;   ///< rotation rate about +z (Omega c / a_inf)
  Vec3 at(const Vec3& x) const { return hub_velocity + cross(Vec3{0, 0, omega}, x); }
};

/// Steady solution method (solve_steady).
enum class SteadyMethod : std::uint8_t {
  Newton,      ///< 2-D: Newton on the discrete steady equations, finite-difference Jacobian (coloured),
               ///< sparse LU, pseudo-transient continuation; Gamma is an unknown with the Kutta row
  PseudoTime,  ///< cycled pseudo-time steps of the AF scheme (any grid)
};

/// When step() updates the Kutta circulation (and its convection along the wake) in its AF
/// sub-iterations.
enum class KuttaUpdate : std::uint8_t {
  EverySweep,   ///< after every sweep and Anderson mix: the circulation of the new level is iterated
  OncePerStep,  ///< held within the sub-iterations, updated from the solved step (one step behind)
};

/// Solution method of the implicit system of one physical time step (step()).
enum class StepMethod : std::uint8_t {
  Newton,  ///< 2-D: Newton with the coloured FD Jacobian and sparse LU (robust at any dt); AF in 3-D
  AF,      ///< AF sweeps as sub-iterations, Anderson-accelerated (any grid)
};

struct SolverOptions {
  FarFieldType far_field = FarFieldType::Characteristic;
  TimeScheme time_scheme = TimeScheme::BDF2;
  double dt = 0.05;           ///< physical time step (nd, c / a_inf)
  int newton_iterations = 4;  ///< sub-iterations per step
  double newton_drop = 1e-3;  ///< stop sub-iterating when ||N|| fell by this factor
  /// Anderson acceleration depth of the sub-iterations (0: plain AF sub-iterations), see anderson.hpp.
  /// The last sub-iteration of a step is not mixed, so two sub-iterations are plain AF sweeps.
  int anderson_depth = 8;
  StepMethod step_method = StepMethod::Newton;
  /// Keep the convective terms of the time-linearised density in the AF factors: 2 dt U_k delta_k in
  /// a time step (the linearised operator is (d_t + U d_x)^2 - a^2 d_xx: the mass change and the flux
  /// each give one dt U delta), dtau U_k delta_k in the steady pseudo-time iteration. With half the
  /// time-step term the shocks closing the leading-edge supersonic bubbles of the 2500 rpm hover began
  /// to oscillate after ~2500 steps at 2 sub-iterations. In 3-D the three-factor product of these
  /// terms makes the pseudo-time iteration diverge on some grids (exactly parallel planes with a
  /// uniform gradient, test_3d.cpp); without them it converges.
  bool af_convection = true;
  /// Eta sweeps through the wake and slit cuts (the cut point's row couples both sides) instead of
  /// lagging the partner side by a sub-iteration. Faster sub-iterations at small steps (lifting hover,
  /// dt 0.05: ||N|| drop in 48 sweeps 7e-7 against 3e-5), but with the Kutta circulation explicit it
  /// destabilises antisymmetric modes at larger steps (non-lifting hover, dt 0.1, wall spacing 0.004:
  /// |cn| grew to 10 within 50 deg), so it is off by default.
  bool implicit_cut = false;
  /// EverySweep: each new Kutta value shifts the whole near-wake jump, which the next sweep meets as a
  /// forcing; with few sub-iterations at larger steps that leaves a spanwise-alternating circulation
  /// mode on the outer blade (tiny forward case, dt 0.21 c/a_inf, 4 sub-iterations: a 35/rev thrust
  /// oscillation of 9 %, torque 18 % high). OncePerStep (the default) removes it there (periodic to
  /// 1e-3, loads within 0.06 % of half the step) at the price of a circulation one step behind. It was
  /// not the default while the transonic hover drifted on long marches (a far-field fault, fixed);
  /// the Caradonna-Tung validations now pass with either (docs/status.md).
  KuttaUpdate kutta_update = KuttaUpdate::OncePerStep;
  double nu_c = 1.5;      ///< artificial density coefficient C
  double mach_c = 0.95;   ///< switching Mach number M_c
  bool bias_span = true;  ///< also bias density in zeta (3-D)
  /// Width over which the corners of the switch nu = min(1, max(0, C (1 - Mc^2/M^2))) are rounded
  /// (softplus); 0 gives the sharp switch, on which Newton stalls at nodes with M ~ Mc.
  double switch_smoothing = 0.01;
  double steady_dt_min = 0.05;  ///< pseudo time step cycle (steady mode), geometric
  double steady_dt_max = 20.0;
  int steady_cycle = 8;
  SteadyMethod steady_method = SteadyMethod::Newton;
  /// Newton: initial pseudo-transient CFL (diagonal shift |J_nn| / CFL on mass rows), grown as the
  /// residual falls (switched evolution relaxation); large values give plain Newton.
  double newton_cfl0 = 1e3;
  double divergence_limit = 1e8;  ///< residual growth factor treated as divergence
};

/// Accumulated wall time per phase of the solver [s] (benchmarks; reset with reset_phase_times()).
struct PhaseTimes {
  double metrics = 0.0;   ///< metrics, Jacobian, frame/grid fluxes (moving grid, set_frame)
  double residual = 0.0;  ///< density, fluxes and the unfactored residual N
  double sweeps = 0.0;    ///< AF factor assembly and tridiagonal sweeps
  double boundary = 0.0;  ///< far field, Kutta/circulation, cut jumps, ghosts
  int steps = 0;          ///< physical steps taken
  int sweeps_calls = 0;   ///< factor_and_solve calls (sub-iterations)
};

struct IterationRecord {
  int step = 0;
  int iteration = 0;
  double residual_l2 = 0.0;  ///< RMS of J-scaled mass residual over solved nodes
  double residual_max = 0.0;
  double dphi_max = 0.0;
  /// Nodes whose artificial-density switch is on (nu > 0). With the rounded switch (switch_smoothing)
  /// that begins somewhat below M_c; blocks of nodes below the band count as off.
  int supersonic_points = 0;
  /// Grid indices (i, j, k) of the node with the largest |J-scaled residual| (residual_max); -1 before
  /// an evaluation. Where the norm sits matters as much as its size: on the rotor grids most of it is
  /// the tip-slit cut pair next to the fold (docs/status.md).
  int worst_i = -1, worst_j = -1, worst_k = -1;
};

/// What the solver carries from one time step to the next: the time levels of the BDF2 history, the
/// circulation, the GCL volumes, the grid's position and velocity, the frame and the induced velocity.
/// Everything else (metrics, frame and grid fluxes, density) follows from these. A PotentialSolver on
/// the same grid topology and options that restores a state steps on exactly as the one that saved it
/// did: implicit coupling repeats a step from its saved start, a checkpoint resumes a run.
struct SolverState {
  double time = 0.0;           ///< nd time of the state
  int step = 0;                ///< steps taken to reach it
  bool have_previous = false;  ///< level n - 1 exists (the next step is BDF2 if the scheme is)
  bool grid_moved = false;     ///< set_grid_positions since the last step: its velocity stands
  FrameMotion frame;
  std::vector<Vec3> induced;           ///< per spanwise station (empty: none)
  std::vector<Vec3> x, xdot;           ///< grid nodes (Grid::size(), ghost row included)
  std::vector<Vec3> x_previous;        ///< grid nodes one step before the state (empty: as x)
  /// Grid nodes of the state's own step when set_grid_positions has moved the grid on since (empty: x).
  std::vector<Vec3> x_level;
  NodeArray phi, phi_n;                ///< potential at the state and at the level before it
  NodeArray mass, mass_n;              ///< rho / J at the state and the level before it
  NodeArray volume, volume_n;          ///< GCL node volumes at the state and the level before it
  std::vector<double> gamma, gamma_n;  ///< cut circulation at the state and the level before it
};

class PotentialSolver {
 public:
  /// @throws std::invalid_argument for an inconsistent grid or options (names the field).
  PotentialSolver(Grid grid, FrameMotion frame, SolverOptions options);

  const Grid& grid() const { return g_; }
  const SolverOptions& options() const { return opt_; }
  SolverOptions& options() { return opt_; }
  double time() const { return time_; }
  int step_index() const { return nstep_; }

  /// Potential at every stored node (ghost row included, index Grid::idx). Writable so that tests can
  /// set Dirichlet data on Fixed boundaries or an initial field; call refresh() afterwards.
  NodeArray& phi() { return phi_; }
  const NodeArray& phi() const { return phi_; }
  const NodeArray& density() const { return rho_; }
  /// Local Mach number of the flow relative to the (moving) grid, |grad Phi - V_f - xdot| / a, at a node:
  /// on the surface the Mach number relative to the moving blade.
  double mach(std::size_t n) const;
  /// Velocity relative to the blade frame surface/grid, q = grad Phi - V_f, at a node.
  Vec3 relative_velocity(std::size_t n) const;
  /// Potential jump Gamma = Phi_upper - Phi_lower per (i,k) for cut nodes (upper index i).
  const std::vector<double>& circulation() const { return gamma_; }
  const FrameMotion& frame() const { return frame_; }

  /// Recompute ghosts, circulation and density from the current Phi, and restart the time history
  /// from it (levels n and n-1 = this state; the next step is BDF1).
  void refresh();
  /// Set the frame motion for the next step (forward flight: hub velocity in blade axes).
  void set_frame(const FrameMotion& f);
  /// Grid node positions (size Grid::size(), ghost row ignored) at the END of the next step. The grid
  /// velocity is the backward difference of the step's time scheme: (3 x^{n+1} - 4 x^n + x^{n-1}) /
  /// (2 dt) under BDF2, (x^{n+1} - x^n) / dt for a BDF1 step, so that it is the velocity at t^{n+1}
  /// where the step evaluates Phi_t and the wall condition; metrics and the GCL volume follow. Calling
  /// it again before the step replaces the earlier positions.
  void set_grid_positions(const std::vector<Vec3>& x_next);

  /// Steady solution by cycled pseudo time stepping. tolerance on residual_l2 relative to the first.
  SolveStatus solve_steady(int max_iterations, double tolerance,
                           std::vector<IterationRecord>* history = nullptr);
  /// One physical time step of size options().dt with Newton sub-iterations.
  SolveStatus step(std::vector<IterationRecord>* history = nullptr);
  /// Last evaluated residual (RMS, J-scaled). After step(): that of the last sub-iteration, before
  /// its correction (the final state of a step has its density evaluated, not its residual).
  double residual_l2() const { return last_res_; }
  /// Induced velocity that the grid's planar wake does not represent (nd, blade-frame axes), one vector
  /// per spanwise station k (empty: none). It enters the wall boundary condition as a transpiration
  /// velocity, (grad Phi - V_f - xdot) . n = -v_i . n, which is the partial angle of attack of the
  /// induced-inflow correction (flow-methods 1.9): a downwash v_i = (0, 0, -w) at a section moving at
  /// U_T lowers its angle of attack by atan(w / U_T) without regridding.
  void set_induced_velocity(std::vector<Vec3> v);
  const std::vector<Vec3>& induced_velocity() const { return induced_; }
  /// Evaluates the steady residual of the current Phi (fills residual_field()); returns its RMS.
  double evaluate_steady_residual();
  /// Mass residual N per node of the last evaluation (unscaled; 0 at nodes that are not solved), e.g.
  /// for output fields and for locating where a solve stalls.
  const NodeArray& residual_field() const { return res_; }
  /// Geometric node volume (1/J) per node; residual_field()/node_volume() is the J-scaled residual.
  const NodeArray& node_volume() const { return vol_geo_; }
  const PhaseTimes& phase_times() const { return times_; }
  void reset_phase_times() { times_ = PhaseTimes{}; }

  /// The state between two steps (SolverState), a copy.
  SolverState state() const;
  /// Continue from s, saved by this solver or by another one on a grid of the same sizes: the next
  /// steps reproduce those that followed s to the bit (same options and thread count).
  /// @throws std::invalid_argument when the state's sizes do not fit this grid.
  void restore(const SolverState& s);

 private:
  struct Faces {           // face between node n and n + e_d, stored at n
    NodeArray a0, a1, a2;  // flux coefficients S_d . S_m / vol
    NodeArray w;           // total volume flux of (V_f + xdot) through the face
    NodeArray wg;          // grid-velocity part (GCL)
    NodeVec3Array area;    // face area vector (closes the node cells in 3-D)
  };
  /// f(solver level, state level) for each time-level field of SolverState (state() and restore()).
  template <class Solver, class State, class F>
  static void each_level(Solver& self, State& s, F f);
  void compute_metrics();
  void compute_frame_terms();
  void frame_flux_row(int d, int j, int k);
  void frame_divergence_row(int j, int k);
  Vec3 cell_centre(int i, int j, int k) const;
  void compute_cell_centres();
  Vec3 wall_face_area(int i, int k) const;
  void node_metrics_row(int j, int k);
  void face_metrics_row(int d, int j, int k);
  template <class Row>
  void each_face_row(Row row) const;
  void update_ghost_phi();
  void update_circulation(bool steady);
  void enforce_cut_jumps();
  void apply_boundary_conditions(bool steady);
  struct RowNorms {  // per (k, j) row: sum of squares and max of the J-scaled residual, counts
    std::vector<double> sum, max;
    std::vector<int> supersonic, count, imax;  // imax: i of the row's largest |residual|
  };
  void row_differences(int j, int k);
  void plane_density(int k, bool steady, bool residual_inputs);
  // residual_inputs false: the gradient, a^2 and density of the state only, without the switch and
  // the contravariant velocities, which only a residual evaluation (that recomputes them) reads
  void compute_density(bool steady, bool residual_inputs = true);
  template <int D>
  void row_fluxes(int j, int k);
  void plane_fluxes(int k);
  double node_balance(int i, int k, std::size_t n, bool steady, bool bdf2) const;
  void plane_residual(int k, bool steady, RowNorms& rn);
  double evaluate_residual(bool steady, IterationRecord& rec);
  void factor_and_solve(double dtau, bool steady);
  struct SweepBoundary {  // implicit far-field rows: delta_b - weight delta_part = defect
    const NodeArray& weight;
    const NodeArray& defect;
    const std::vector<std::size_t>& part;
  };
  struct SweepLine;
  bool cut_column(int i, int k) const;
  void factor_row(int d, std::size_t n, double dtau, double& a, double& b, double& c) const;
  static void far_field_end_row(const SweepBoundary& bnd, std::size_t b, std::size_t c, double& rhs,
                                double& off_diagonal);
  void assemble_line(int d, double dtau, const SweepBoundary& bnd, SweepLine& L) const;
  void solve_line(SweepLine& L);
  void sweep_through_cut(int i, int k, double dtau, const SweepBoundary& bnd, SweepLine& L);
  void assemble_factor(int d, double dtau, const SweepBoundary& bnd);
  void assemble_plane(int d, int k, double dtau);
  void assemble_nodes(int d, std::size_t n0, std::size_t n1, double dtau);
  void solved_factor_rows(std::size_t n0, std::size_t n1, std::size_t s, const double* add, const double* rt,
                          const double* uc, const double* sc, double cu);
  void solve_zeta_lines(double dtau, const SweepBoundary& bnd, std::size_t planes);
  void far_field_factor_rows(int d, std::size_t p0, std::size_t p1, const SweepBoundary& bnd);
  void solve_plane(int d, int k);
  void thomas_lines(std::size_t base, int count, std::size_t lstep, std::size_t s, int len);
  void solve_lines(int d);
  void solve_eta_lines_through_cuts(double dtau, const SweepBoundary& bnd);
  void average_cut_pair_residuals(int k);
  /// phi += dphi at the solved nodes; returns max |dphi|.
  double apply_update();
  Vec3 node_gradient(std::size_t n) const;
  Vec3 induced_at(int k) const { return induced_.empty() ? Vec3{} : induced_[static_cast<std::size_t>(k)]; }
  bool solved(int i, int j, int k) const;
  bool is_fold(int i, int j, int k) const;
  void relax_fold_nodes();
  double phi_far(std::size_t n) const;
  struct FarFieldRow {
    double value;   ///< what the boundary node should take
    double weight;  ///< its sensitivity to the inward neighbour
  };
  struct Tangential {
    double weight = 0.0;  ///< sum of |U_t| over the boundary's directions with an upwind neighbour
    double upwind = 0.0;  ///< sum of |U_t| times that neighbour's disturbance
  };
  FarFieldRow far_field_row(std::size_t b, std::size_t c, const Vec3& e, double dn, bool steady,
                            const Tangential& t) const;
  struct TangentialBasis {
    Vec3 dual[2]{};           ///< dual basis of the boundary's two grid directions
    std::size_t stride[2]{};  ///< index steps along them
    std::uint8_t has[2]{};    ///< 1: a neighbour at - stride exists, 2: at + stride
    int count = 0;            ///< 0 where left out (2-D, degenerate tangents)
  };
  Tangential tangential_upwind(std::size_t pair) const;
  TangentialBasis tangential_basis(std::size_t pair) const;
  FarFieldRow far_field_row(std::size_t pair, bool steady) const;  ///< ff_pairs_[pair], cached geometry
  double far_field_value(std::size_t b, std::size_t c, bool steady) const;
  void compute_far_field_geometry();
  /// (boundary node, inward neighbour) pairs of the far-field boundaries.
  std::vector<std::pair<std::size_t, std::size_t>> far_field_pairs() const;
  SolveStatus solve_steady_newton(int max_iterations, double tolerance,
                                  std::vector<IterationRecord>* history);
  void newton_system(double gamma, std::vector<double>& F, bool steady);
  SolveStatus newton_solve(bool steady, int max_iterations, double tolerance,
                           std::vector<IterationRecord>* history);
  void finish_steady();
  /// Boundary values, Kutta/circulation, cut jumps and ghosts from the current Phi.
  void project(bool steady, bool kutta = true);
  SolveStatus check_and_restore(const NodeArray& backup, double res0, double res);
  /// After the last sub-iteration of a step: Phi and rho finite and the last correction not grown
  /// past divergence_limit times the first; otherwise Phi is restored from backup.
  SolveStatus check_final_update(const NodeArray& backup, double dphi_first, double dphi_last);

  Grid g_;
  PhaseTimes times_;
  FrameMotion frame_;
  SolverOptions opt_;
  int dims_ = 2;
  double time_ = 0.0;
  int nstep_ = 0;
  double last_res_ = 0.0;
  double dtau_eff_ = 0.05;  // 1 / c_t of the current step
  // node metrics
  NodeVec3Array s0_, s1_, s2_;
  NodeArray vol_geo_;
  NodeVec3Array metric_dx_[3];             // compute_metrics: node differences of x
  NodeVec3Array centres_;                  // 3-D: cell centres at each cell's lowest corner
  NodeArray vol_, vol_n_, vol_nm1_;        // GCL volumes at n+1, n, n-1
  NodeArray div_frame_;                    // discrete divergence of the frame-velocity flux per node
  NodeArray div_grid_;                     // discrete divergence of the grid-velocity flux per node
  std::vector<Tangential> ff_tangential_;  // apply_boundary_conditions: per far-field pair
  std::vector<TangentialBasis> ff_basis_;  // compute_far_field_geometry: per far-field pair (3-D)
  NodeVec3Array node_vf_, node_xdot_;      // frame velocity V_f(x) and grid velocity per node
  NodeArray frame_flux_[3];                // compute_frame_terms: frame-velocity flux per face
  Faces f_[3];
  // state
  NodeArray phi_, phi_n_, phi_nm1_, mass_n_, mass_nm1_;
  NodeArray rho_, nu_, a2_, res_, rhs_, dphi_;
  NodeArray dphi_d_[3];        // node differences of Phi
  NodeArray scratch_flux_[3];  // evaluate_residual: face mass fluxes
  RowNorms row_norms_;
  NodeArray sweep_bw_, sweep_bdef_;  // factor_and_solve: implicit far-field rows
  std::vector<std::size_t> sweep_bpart_;
  std::vector<std::pair<std::size_t, std::size_t>> ff_pairs_;  // far_field_pairs(), fixed by the grid
  std::vector<Vec3> ff_dir_;     // unit direction inward neighbour -> boundary node, per pair
  std::vector<double> ff_dist_;  // their distance
  // per node: not solved (boundary, ghost), solved interior, solved j = 0 wall / cut node, tip-slit fold
  enum class NodeKind : std::uint8_t { Boundary, Solved, Wall, Cut, Fold };
  std::vector<NodeKind, StaggeredAllocator<NodeKind>> kind_;
  bool grid_at_rest_ = false;  // every node_xdot_ is zero (set where node_xdot_ is filled)
  NodeArray sweep_scale_;  // dtau^2 a^2 / (rho vol) of the current factor_and_solve
  // the factors' dtau U multiplier, set by factor_and_solve (SolverOptions::af_convection)
  double convection_scale_ = 0.0;
  NodeArray fa_, fb_, fc_;  // factor rows of the current sweep direction, per node
  NodeArray step_x_;        // step(): the sub-iterate before the update (Anderson)
  AndersonMixer aa_{0};
  std::size_t stride_[3] = {0, 0, 0};  // index offset of the neighbour along xi, eta, zeta
  std::vector<Vec3> induced_;          // per station: induced velocity applied by transpiration (empty: none)
  NodeArray rt_[3];                    // biased face density per direction
  NodeArray uc_[3];                    // node contravariant relative velocities
  std::vector<double> gamma_, gamma_n_, gamma_nm1_;
  std::vector<double> gamma_src_, gamma_w_;  // Newton step: frozen wake-convection weights
  NodeArray mass_cur_;
  NodeVec3Array grad_;             // node gradient of Phi (last density evaluation)
  NodeArray held_;                 // Newton: values of held (Fixed) nodes at the start of the solve
  std::vector<double> nu_frozen_;  // Newton Jacobian: switch held at the base state (empty: live)
  struct NewtonCache;
  std::shared_ptr<NewtonCache> ncache_;  // 2-D Newton: colouring and last factorised Jacobian
  std::vector<Vec3> x_n_, x_nm1_;        // grid nodes at the last two completed steps (grid velocity)
  bool x_levels_equal_ = true;           // x_nm1_ == x_n_: a fixed grid need not shift them
  bool have_nm1_ = false;
  bool grid_moving_ = false;
};

}  // namespace rotor::flow
