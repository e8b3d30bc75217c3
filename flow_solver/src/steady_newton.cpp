// Steady 2-D solution by Newton's method on the discrete equations (SteadyMethod::Newton).
//
// Unknowns: Phi at every real node of the plane (j = 0 .. nj-1) and, on a C grid, the circulation
// Gamma. Rows:
//   * mass balance (the same residual as the AF path, divided by the node volume) at solved nodes;
//   * at a wake-cut pair the upper node carries the balance of the cell straddling the cut and the
//     lower node the jump Phi_upper - Phi_lower = Gamma;
//   * far-field nodes: Phi_b - (far-field value) (far_field_value, steady form);
//   * held nodes (FarFieldType::Fixed, Fixed walls): Phi_b - Phi_b(start);
//   * Kutta row: Gamma - (Phi_TE,upper - Phi_TE,lower).
// The Jacobian is built by one-sided finite differences with a distance-2 colouring of the
// (conservative) stencil: xi radius 3 (artificial density upwinds the face density, which depends on
// the node gradient), eta radius 3, and the same radius across the cut to the partner side. Gamma has
// its own colour (dense column). Each step solves (J - D/CFL) dx = -F with Eigen's SparseLU, D the
// magnitude of the mass-row diagonal; CFL grows as the residual falls (switched evolution
// relaxation) and a backtracking line search on ||F|| guards each step.
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <vector>

#include "rotor/flow/potential_solver.hpp"

namespace rotor::flow {

namespace {
double l2(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / std::max<std::size_t>(v.size(), 1));
}
}  // namespace

// F(Phi, Gamma) for the current phi_ (real nodes) and the given Gamma. Row r = j * ni + i, then Gamma.
void PotentialSolver::newton_system(double gamma, std::vector<double>& F) {
  const Grid& g = g_;
  const int ni = g.ni, nj = g.nj;
  const bool lifting = g.n_wake > 0;
  const int iu = g.i_te_upper(), il = g.i_te_lower();
  if (lifting)
    for (int i = 0; i <= iu; ++i) gamma_[g.sidx(i, 0)] = gamma;
  update_ghost_phi();
  IterationRecord rec;
  evaluate_residual(true, rec);
  F.assign(static_cast<std::size_t>(ni) * nj + (lifting ? 1 : 0), 0.0);
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const std::size_t n = g.idx(i, j, 0), r = static_cast<std::size_t>(j) * ni + i;
      if (!solved(i, j, 0)) continue;  // boundary rows below
      if (j == 0 && g.jmin[g.sidx(i, 0)] == JminType::Cut && i > ni / 2) {
        const int p = g.partner[i];
        F[r] = phi_[g.idx(p, 0, 0)] - phi_[n] - gamma_[g.sidx(p, 0)];
      } else {
        F[r] = res_[n] / vol_geo_[n];
      }
    }
  if (opt_.far_field == FarFieldType::Fixed) {
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
        if (!solved(i, j, 0)) {
          const std::size_t n = g.idx(i, j, 0);
          F[static_cast<std::size_t>(j) * ni + i] = phi_[n] - held_[n];
        }
  } else {
    for (int i = 0; i < ni; ++i)
      if (g.jmin[g.sidx(i, 0)] == JminType::Fixed) F[i] = phi_[g.idx(i, 0, 0)] - held_[g.idx(i, 0, 0)];
    for (const auto& [b, c] : far_field_pairs()) {
      const int i = static_cast<int>(b % ni), j = static_cast<int>(b / ni) - 1;
      F[static_cast<std::size_t>(j) * ni + i] = phi_[b] - far_field_value(b, c, true);
    }
  }
  if (lifting) F.back() = gamma - (phi_[g.idx(iu, 0, 0)] - phi_[g.idx(il, 0, 0)]);
}

SolveStatus PotentialSolver::solve_steady_newton(int max_iterations, double tolerance,
                                                 std::vector<IterationRecord>* history) {
  const Grid& g = g_;
  const int ni = g.ni, nj = g.nj;
  const bool lifting = g.n_wake > 0;
  const int iu = g.i_te_upper(), il = g.i_te_lower();
  const std::size_t nphi = static_cast<std::size_t>(ni) * nj, nu = nphi + (lifting ? 1 : 0);
  const std::vector<double> backup = phi_;
  held_ = phi_;
  double gamma = lifting ? phi_[g.idx(iu, 0, 0)] - phi_[g.idx(il, 0, 0)] : 0.0;

  // Conservative dependency stencil: rows influenced by the unknown at (i, j).
  constexpr int rx = 3, ry = 3;
  auto near_cut = [&](int i) { return lifting && (i <= iu + rx || i >= il - rx); };
  auto rows_of = [&](int i, int j, std::vector<int>& rows) {
    rows.clear();
    for (int jj = std::max(0, j - ry); jj <= std::min(nj - 1, j + ry); ++jj)
      for (int ii = std::max(0, i - rx); ii <= std::min(ni - 1, i + rx); ++ii) rows.push_back(jj * ni + ii);
    if (near_cut(i) && j <= ry) {
      const int m = ni - 1 - i;
      for (int jj = 0; jj <= ry - j; ++jj)
        for (int ii = std::max(0, m - rx); ii <= std::min(ni - 1, m + rx); ++ii) rows.push_back(jj * ni + ii);
    }
    if (lifting && j == 0 && (i == iu || i == il)) rows.push_back(static_cast<int>(nphi));
  };
  // Distance-2 colouring (greedy): columns sharing a row get different colours.
  std::vector<std::vector<int>> row_cols(nu);
  std::vector<std::vector<int>> col_rows(nphi);
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const int c = j * ni + i;
      rows_of(i, j, col_rows[c]);
      std::sort(col_rows[c].begin(), col_rows[c].end());
      col_rows[c].erase(std::unique(col_rows[c].begin(), col_rows[c].end()), col_rows[c].end());
      for (int r : col_rows[c]) row_cols[r].push_back(c);
    }
  std::vector<int> colour(nphi, -1);
  int ncol = 0;
  {
    std::vector<int> mark;
    for (std::size_t c = 0; c < nphi; ++c) {
      for (int r : col_rows[c])
        for (int o : row_cols[r])
          if (colour[o] >= 0) {
            if (static_cast<int>(mark.size()) <= colour[o]) mark.resize(colour[o] + 1, -1);
            mark[colour[o]] = static_cast<int>(c);
          }
      int k = 0;
      while (k < static_cast<int>(mark.size()) && mark[k] == static_cast<int>(c)) ++k;
      colour[c] = k;
      ncol = std::max(ncol, k + 1);
    }
  }
  std::vector<std::vector<int>> members(ncol);
  for (std::size_t c = 0; c < nphi; ++c) members[colour[c]].push_back(static_cast<int>(c));

  auto node_of = [&](int c) { return g.idx(c % ni, c / ni, 0); };
  std::vector<double> F, Ft, dx(nu);
  newton_system(gamma, F);
  // Row-norm over the mass rows reported as residual_l2 (same scaling as the AF path).
  auto mass_norm = [&](const std::vector<double>& f) {
    double s = 0;
    int cnt = 0;
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
        if (solved(i, j, 0)) { s += f[static_cast<std::size_t>(j) * ni + i] * f[static_cast<std::size_t>(j) * ni + i]; ++cnt; }
    return std::sqrt(s / std::max(cnt, 1));
  };
  double fn = l2(F);
  const double r0 = std::max(mass_norm(F), 1e-300), f0 = std::max(fn, 1e-300);
  double cfl = opt_.newton_cfl0;
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  std::vector<Eigen::Triplet<double>> trip;
  SolveStatus status = SolveStatus::NotConverged;
  for (int it = 0; it <= max_iterations; ++it) {
    IterationRecord rec;
    rec.step = nstep_;
    rec.iteration = it;
    rec.residual_l2 = mass_norm(F);
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
        if (solved(i, j, 0)) {
          rec.residual_max = std::max(rec.residual_max, std::abs(F[static_cast<std::size_t>(j) * ni + i]));
          if (nu_[g.idx(i, j, 0)] > 0) ++rec.supersonic_points;
        }
    last_res_ = rec.residual_l2;
    if (!std::isfinite(fn)) { status = SolveStatus::NonFinite; if (history) history->push_back(rec); break; }
    if ((rec.residual_l2 <= tolerance * r0 && fn <= tolerance * f0) || fn < 1e-14) {
      status = SolveStatus::Ok;
      if (history) history->push_back(rec);
      break;
    }
    if (it == max_iterations) { if (history) history->push_back(rec); break; }
    // Jacobian by coloured finite differences.
    trip.clear();
    const std::vector<double> phi0 = phi_;
    for (int k = 0; k < ncol; ++k) {
      double eps = 0;
      for (int c : members[k]) {
        const std::size_t n = node_of(c);
        const double e = 1e-7 * std::max(1.0, std::abs(phi0[n]));
        phi_[n] = phi0[n] + e;
        eps = e;
      }
      (void)eps;
      newton_system(gamma, Ft);
      for (int c : members[k]) {
        const std::size_t n = node_of(c);
        const double e = phi_[n] - phi0[n];
        for (int r : col_rows[c]) {
          const double v = (Ft[r] - F[r]) / e;
          if (v != 0.0) trip.emplace_back(r, c, v);
        }
        phi_[n] = phi0[n];
      }
    }
    if (lifting) {
      const double e = 1e-7 * std::max(1.0, std::abs(gamma));
      newton_system(gamma + e, Ft);
      for (std::size_t r = 0; r < nu; ++r) {
        const double v = (Ft[r] - F[r]) / e;
        if (v != 0.0) trip.emplace_back(static_cast<int>(r), static_cast<int>(nphi), v);
      }
    }
    // pseudo-transient diagonal on the mass rows
    std::vector<double> diag(nu, 0.0);
    for (const auto& t : trip)
      if (t.row() == t.col()) diag[t.row()] = t.value();
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        if (!solved(i, j, 0)) continue;
        const int r = j * ni + i;
        if (j == 0 && g.jmin[g.sidx(i, 0)] == JminType::Cut && i > ni / 2) continue;
        if (std::isfinite(cfl)) trip.emplace_back(r, r, -std::abs(diag[r]) / cfl);
      }
    Eigen::SparseMatrix<double> J(static_cast<int>(nu), static_cast<int>(nu));
    J.setFromTriplets(trip.begin(), trip.end());
    J.makeCompressed();
    lu.compute(J);
    if (lu.info() != Eigen::Success) { status = SolveStatus::Diverged; break; }
    Eigen::VectorXd rhs(static_cast<int>(nu));
    for (std::size_t r = 0; r < nu; ++r) rhs[static_cast<int>(r)] = -F[r];
    const Eigen::VectorXd d = lu.solve(rhs);
    // line search on ||F||
    double lam = 1.0, fnew = 0;
    bool accepted = false;
    for (int ls = 0; ls < 6; ++ls) {
      for (std::size_t c = 0; c < nphi; ++c) phi_[node_of(static_cast<int>(c))] = phi0[node_of(static_cast<int>(c))] + lam * d[static_cast<int>(c)];
      const double gnew = lifting ? gamma + lam * d[static_cast<int>(nphi)] : 0.0;
      newton_system(gnew, Ft);
      fnew = l2(Ft);
      if (std::isfinite(fnew) && fnew < fn * (1.0 - 1e-4 * lam)) {
        gamma = gnew;
        accepted = true;
        break;
      }
      lam *= 0.5;
    }
    double dmax = 0;
    for (std::size_t c = 0; c < nphi; ++c) dmax = std::max(dmax, std::abs(lam * d[static_cast<int>(c)]));
    rec.dphi_max = accepted ? dmax : 0.0;
    if (history) history->push_back(rec);
    if (!accepted) {
      // restore and continue with a smaller pseudo-time step
      phi_ = phi0;
      newton_system(gamma, F);
      cfl = std::isfinite(cfl) ? cfl * 0.1 : 10.0;
      // No descent even with a small pseudo step: stagnation (round-off level or a non-smooth
      // switch). Keep the state; the caller sees NotConverged with the residual reached.
      if (cfl < 1e-3) { status = SolveStatus::NotConverged; break; }
      continue;
    }
    const double ratio = fn / fnew;
    F.swap(Ft);
    fn = fnew;
    cfl = std::min(cfl * std::max(1.0, ratio), 1e12);
    if (cfl >= 1e12) cfl = INFINITY;
  }
  if (status == SolveStatus::NonFinite || status == SolveStatus::Diverged) {
    phi_ = backup;
    refresh();
    return status;
  }
  newton_system(gamma, F);  // leaves ghosts, density, residual consistent with the final state
  finish_steady();
  return status;
}

}  // namespace rotor::flow
