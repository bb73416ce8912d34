// The fast solver: Newton's method on the log-space equation, each Newton
// step solved by BiCGStab preconditioned with an aggregation multigrid
// V-cycle.
//
// Why this keeps the log-space property: we never form psi. The equation is
//     F_x(U) = U_x - ln 4 + ln sum_{n ~ x} exp(-U_n) = 0
// (the Gauss-Seidel residual of log_potential.hpp). Its Jacobian is
//     J = I - Pi,   Pi_xn = exp(-U_n) / sum_m exp(-U_m),
// a row-substochastic matrix: every entry is in [0, 1] whatever U is, so the
// linear algebra is well scaled on any map, including a 10^6-cell maze where
// psi is 10^-500000. F is convex in U and J is an M-matrix, so Newton's method
// converges monotonically from above after its first step (Ortega and
// Rheinboldt, 13.3.4); in practice it takes a handful of steps from the
// initial guess below.
//
// Initial guess: one pass over the cells in breadth-first order from the goal.
// A cell with k already-valued neighbours (log-mean-exp Ubar) and m not yet
// valued free neighbours gets psi = psibar (2 - sqrt(4 - m k)) / m, the value
// for which the unvalued neighbours, assumed to decay by the same ratio,
// satisfy the 5-point equation. It is exact in a one-cell corridor
// (ratio 2 - sqrt 3) and flat (ratio 1) in an open room, so the guess is good
// to O(1) in U where psi spans thousands of orders of magnitude.
//
// Multigrid: aggregates are the 4-connected free components of each 2x2 block
// (then of 2x2 blocks of aggregates, and so on), so one-cell walls and
// corridors are respected at every level. The coarse operators are Galerkin
// products R J P with piecewise-constant P and R = P^T: one O(nnz) scatter per
// level and Newton step, through an index map built once per map. Smoother:
// forward / backward Gauss-Seidel; W-cycle; BiCGStab around it (plain
// aggregation is a weak cycle on its own). Everything is sequential, so the result does
// not depend on the thread count.
//
// The hierarchy is kept with the potential (LogPotential::solver_cache), so a
// re-solve after new obstacles reuses it: blocked or cut-off cells become
// identity rows (their U is +inf and their weight in every neighbour's row
// exp(-inf) = 0), and Newton starts from the previous U.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <queue>

#include "core/error.hpp"
#include "planning/log_potential.hpp"

namespace tagalong::planning {

namespace {

constexpr double kLn4 = 1.3862943611198906;

struct Level {
  int n = 0;
  std::vector<int> ptr, col, diag;  // CSR; diag[i] = position of (i, i)
  std::vector<double> val, inv_diag;
  std::vector<int> agg;             // node -> node of the next level
  std::vector<int> cmap;            // nnz -> nnz of the next level (Galerkin scatter)
  std::vector<int> bx, by;          // block coordinates at this level
  std::vector<double> x, b, r, y;   // scratch
};

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Aggregates of `f` (components of each 2x2 block of its nodes) and the
// coarse level's sparsity with the nnz map.
Level coarsen(Level& f) {
  std::vector<int> parent(f.n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < f.n; ++i)
    for (int p = f.ptr[i]; p < f.ptr[i + 1]; ++p) {
      const int j = f.col[p];
      if (j == i || (f.bx[i] >> 1) != (f.bx[j] >> 1) || (f.by[i] >> 1) != (f.by[j] >> 1)) continue;
      const int a = find_root(parent, i), b = find_root(parent, j);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  Level c;
  f.agg.assign(f.n, -1);
  std::vector<int> id_of_root(f.n, -1);
  for (int i = 0; i < f.n; ++i) {
    const int r = find_root(parent, i);
    if (id_of_root[r] < 0) {
      id_of_root[r] = c.n++;
      c.bx.push_back(f.bx[i] >> 1);
      c.by.push_back(f.by[i] >> 1);
    }
    f.agg[i] = id_of_root[r];
  }
  std::vector<std::vector<int>> cols(c.n);
  for (int i = 0; i < f.n; ++i)
    for (int p = f.ptr[i]; p < f.ptr[i + 1]; ++p) cols[f.agg[i]].push_back(f.agg[f.col[p]]);
  c.ptr.assign(c.n + 1, 0);
  for (int I = 0; I < c.n; ++I) {
    auto& v = cols[I];
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    c.ptr[I + 1] = c.ptr[I] + int(v.size());
  }
  c.col.reserve(c.ptr[c.n]);
  c.diag.assign(c.n, -1);
  for (int I = 0; I < c.n; ++I)
    for (int J : cols[I]) {
      if (J == I) c.diag[I] = int(c.col.size());
      c.col.push_back(J);
    }
  c.val.assign(c.col.size(), 0.0);
  f.cmap.resize(f.col.size());
  for (int i = 0; i < f.n; ++i) {
    const int I = f.agg[i];
    const auto b = c.col.begin() + c.ptr[I], e = c.col.begin() + c.ptr[I + 1];
    for (int p = f.ptr[i]; p < f.ptr[i + 1]; ++p) f.cmap[p] = int(std::lower_bound(b, e, f.agg[f.col[p]]) - c.col.begin());
  }
  return c;
}

void gauss_seidel(Level& L, bool forward) {
  for (int k = 0; k < L.n; ++k) {
    const int i = forward ? k : L.n - 1 - k;
    double s = L.b[i];
    for (int p = L.ptr[i]; p < L.ptr[i + 1]; ++p)
      if (p != L.diag[i]) s -= L.val[p] * L.x[L.col[p]];
    L.x[i] = s * L.inv_diag[i];
  }
}

void spmv(const Level& L, const std::vector<double>& x, std::vector<double>& y) {
  for (int i = 0; i < L.n; ++i) {
    double s = 0;
    for (int p = L.ptr[i]; p < L.ptr[i + 1]; ++p) s += L.val[p] * x[L.col[p]];
    y[i] = s;
  }
}

}  // namespace

// The solver state kept with a potential for warm re-solves.
struct MultigridCache : SolverCache {
  int width = 0, height = 0;
  std::size_t goal = 0;
  std::vector<int> cell_of;       // unknown -> cell
  std::vector<int> index;         // cell -> unknown or -1
  std::vector<std::array<int, 4>> nb_cell;  // per unknown: neighbour cells (+x,-x,+y,-y) or -1 off map
  std::vector<std::array<int, 4>> nb_pos;   // per unknown: nnz position of that neighbour or -1
  std::vector<std::uint8_t> active;         // unknown still free and connected
  std::vector<Level> levels;
  Eigen::PartialPivLU<Eigen::MatrixXd> coarse_lu;
  std::vector<double> F, delta;
  // W-cycle: plain aggregation's coarse corrections are too weak in a
  // V-cycle; a second coarse cycle per level cut BiCGStab's iterations 3-4x
  // on MovingAI maps (48 -> 17 on 8room_000) for about twice a V-cycle's work.
  // On some maps (MovingAI maze512-1-0 with some goals) the W-cycle's second
  // coarse pass amplifies and BiCGStab stalls; the solver then drops to the
  // V-cycle for good (see newton()).
  int cycle_index = 2;
  bool converged = false;  // did the last solve_step reach its tolerance

  void build(const FreeMask& mask, std::size_t goal_cell, const std::vector<int>& order) {
    width = mask.width;
    height = mask.height;
    goal = goal_cell;
    index.assign(std::size_t(width) * height, -1);
    cell_of.clear();
    for (int c : order)
      if (std::size_t(c) != goal) {
        index[c] = int(cell_of.size());
        cell_of.push_back(c);
      }
    const int n = int(cell_of.size());
    Level L;
    L.n = n;
    L.ptr.assign(n + 1, 0);
    L.diag.resize(n);
    nb_cell.resize(n);
    nb_pos.resize(n);
    L.bx.resize(n);
    L.by.resize(n);
    for (int k = 0; k < n; ++k) {
      const int c = cell_of[k], ix = c % width, iy = c / width;
      L.bx[k] = ix;
      L.by[k] = iy;
      L.diag[k] = int(L.col.size());
      L.col.push_back(k);
      const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (int q = 0; q < 4; ++q) {
        const int jx = ix + d[q][0], jy = iy + d[q][1];
        nb_cell[k][q] = mask.in_bounds(jx, jy) ? jy * width + jx : -1;
        nb_pos[k][q] = -1;
        if (nb_cell[k][q] >= 0 && index[nb_cell[k][q]] >= 0) {
          nb_pos[k][q] = int(L.col.size());
          L.col.push_back(index[nb_cell[k][q]]);
        }
      }
      L.ptr[k + 1] = int(L.col.size());
    }
    L.val.assign(L.col.size(), 0.0);
    active.assign(n, 1);
    levels.clear();
    levels.push_back(std::move(L));
    // Coarsen until a dense LU is cheap (every unknown is connected to the
    // goal, so growing blocks always end in a few nodes).
    constexpr int kCoarsest = 120;
    while (levels.back().n > kCoarsest && levels.size() < 40) levels.push_back(coarsen(levels.back()));
    for (auto& lv : levels) lv.x.assign(lv.n, 0.0), lv.b.assign(lv.n, 0.0), lv.r.assign(lv.n, 0.0), lv.y.assign(lv.n, 0.0);
    F.assign(n, 0.0);
    delta.assign(n, 0.0);
  }

  // F and the Jacobian's fine-level values at U; returns max |F| over active unknowns.
  double evaluate(const std::vector<double>& u) {
    Level& L = levels[0];
    double worst = 0;
    for (int k = 0; k < L.n; ++k) {
      L.val[L.diag[k]] = 1.0;
      if (!active[k]) {
        for (int q = 0; q < 4; ++q)
          if (nb_pos[k][q] >= 0) L.val[nb_pos[k][q]] = 0.0;
        F[k] = 0;
        continue;
      }
      double un[4];
      double mu = kInf;
      for (int q = 0; q < 4; ++q) {
        un[q] = nb_cell[k][q] >= 0 ? u[nb_cell[k][q]] : kInf;
        mu = std::min(mu, un[q]);
      }
      double e[4], s = 0;
      for (int q = 0; q < 4; ++q) s += (e[q] = un[q] < kInf ? std::exp(mu - un[q]) : 0.0);
      F[k] = u[cell_of[k]] - (kLn4 + mu - std::log(s));
      worst = std::max(worst, std::abs(F[k]));
      const double inv = 1.0 / s;
      for (int q = 0; q < 4; ++q)
        if (nb_pos[k][q] >= 0) L.val[nb_pos[k][q]] = -e[q] * inv;
    }
    return worst;
  }

  void galerkin() {
    for (std::size_t l = 0; l + 1 < levels.size(); ++l) {
      Level &f = levels[l], &c = levels[l + 1];
      std::fill(c.val.begin(), c.val.end(), 0.0);
      for (int i = 0; i < f.n; ++i) {
        if (l == 0 && !active[i]) continue;  // identity rows would fake a sink on the coarse level
        for (int p = f.ptr[i]; p < f.ptr[i + 1]; ++p) c.val[f.cmap[p]] += f.val[p];
      }
      for (int I = 0; I < c.n; ++I)
        if (c.val[c.diag[I]] == 0.0) c.val[c.diag[I]] = 1.0;  // an aggregate of blocked cells only
    }
    for (auto& lv : levels) {
      lv.inv_diag.resize(lv.n);
      for (int i = 0; i < lv.n; ++i) lv.inv_diag[i] = 1.0 / lv.val[lv.diag[i]];
    }
    const Level& cl = levels.back();
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(cl.n, cl.n);
    for (int i = 0; i < cl.n; ++i)
      for (int p = cl.ptr[i]; p < cl.ptr[i + 1]; ++p) A(i, cl.col[p]) = cl.val[p];
    coarse_lu.compute(A);
  }

  // x_l ~= A_l^{-1} b_l.
  void vcycle(std::size_t l) {
    Level& L = levels[l];
    if (l + 1 == levels.size()) {
      const Eigen::Map<const Eigen::VectorXd> b(L.b.data(), L.n);
      Eigen::Map<Eigen::VectorXd>(L.x.data(), L.n) = coarse_lu.solve(b);
      return;
    }
    std::fill(L.x.begin(), L.x.end(), 0.0);
    gauss_seidel(L, true);
    spmv(L, L.x, L.r);
    Level& C = levels[l + 1];
    std::fill(C.b.begin(), C.b.end(), 0.0);
    for (int i = 0; i < L.n; ++i) C.b[L.agg[i]] += L.b[i] - L.r[i];
    vcycle(l + 1);
    if (cycle_index > 1 && l + 2 < levels.size()) {
      // W-cycle: a second coarse cycle on the coarse residual.
      spmv(C, C.x, C.r);
      for (int i = 0; i < C.n; ++i) C.y[i] = C.x[i], C.b[i] -= C.r[i];
      vcycle(l + 1);
      for (int i = 0; i < C.n; ++i) C.x[i] += C.y[i];
    }
    for (int i = 0; i < L.n; ++i) L.x[i] += C.x[L.agg[i]];
    gauss_seidel(L, false);
  }

  void precondition(const std::vector<double>& in, std::vector<double>& out) {
    levels[0].b = in;
    vcycle(0);
    out = levels[0].x;
  }

  // BiCGStab, right preconditioned, for J delta = -F to relative residual `rel`.
  int solve_step(double rel, int max_it) {
    const int n = levels[0].n;
    std::vector<double> r(n), rhat, p(n, 0.0), v(n, 0.0), ph(n), s(n), sh(n), t(n);
    for (int i = 0; i < n; ++i) r[i] = -F[i];
    std::fill(delta.begin(), delta.end(), 0.0);
    rhat = r;
    const double bnorm = std::sqrt(dot(r, r));
    converged = true;
    if (bnorm == 0) return 0;
    converged = false;
    double rho = 1, alpha = 1, omega = 1;
    int it = 0;
    while (it < max_it) {
      ++it;
      const double rho1 = dot(rhat, r);
      if (rho1 == 0) break;
      const double beta = (rho1 / rho) * (alpha / omega);
      rho = rho1;
      for (int i = 0; i < n; ++i) p[i] = r[i] + beta * (p[i] - omega * v[i]);
      precondition(p, ph);
      spmv(levels[0], ph, v);
      alpha = rho / dot(rhat, v);
      for (int i = 0; i < n; ++i) s[i] = r[i] - alpha * v[i];
      if (std::sqrt(dot(s, s)) <= rel * bnorm) {
        for (int i = 0; i < n; ++i) delta[i] += alpha * ph[i];
        converged = true;
        break;
      }
      precondition(s, sh);
      spmv(levels[0], sh, t);
      const double tt = dot(t, t);
      omega = tt > 0 ? dot(t, s) / tt : 0.0;
      for (int i = 0; i < n; ++i) {
        delta[i] += alpha * ph[i] + omega * sh[i];
        r[i] = s[i] - omega * t[i];
      }
      if (std::sqrt(dot(r, r)) <= rel * bnorm) {
        converged = true;
        break;
      }
      if (omega == 0 || !std::isfinite(omega)) break;
    }
    return it;
  }
};

namespace {

// Newton iterations from pot.u until max |F| <= tol.
void newton(MultigridCache& mg, const PlanningOptions& opts, LogPotential& pot, SolveStats& st) {
  long linear = 0;
  int steps = 0;
  double res = mg.evaluate(pot.u);
  std::vector<double> saved;
  bool accurate = false;  // after a rejected step: solve the next one to the full linear tolerance
  while (res > opts.residual_tol) {
    if (steps >= opts.newton_max_steps || !std::isfinite(res))
      throw RuntimeError("planning: multigrid Newton did not reach residual " + std::to_string(opts.residual_tol) +
                         " in " + std::to_string(steps) + " steps (at " + std::to_string(res) + ")");
    mg.galerkin();
    // Inexact Newton: far from the solution the linearisation, not the
    // linear solve, limits the step, so the linear tolerance follows the
    // residual (Eisenstat and Walker's idea, in its simplest form). A loose
    // solve can give a wild step; such a step is undone and redone accurately.
    const double rel = accurate ? opts.newton_linear_rel : std::clamp(0.1 * res, opts.newton_linear_rel, 0.1);
    int its = mg.solve_step(rel, mg.cycle_index > 1 ? 60 : 300);
    if (!mg.converged && mg.cycle_index > 1) {
      mg.cycle_index = 1;
      its += mg.solve_step(rel, 300);
    }
    linear += its;
    saved.resize(mg.cell_of.size());
    for (std::size_t k = 0; k < mg.cell_of.size(); ++k)
      if (mg.active[k]) {
        double& u = pot.u[mg.cell_of[k]];
        saved[k] = u;
        u = std::max(0.0, u + mg.delta[k]);  // psi <= 1 (maximum principle)
      }
    ++steps;
    const double res_new = mg.evaluate(pot.u);
    if (!accurate && !(res_new <= 10 * res + 1)) {
      for (std::size_t k = 0; k < mg.cell_of.size(); ++k)
        if (mg.active[k]) pot.u[mg.cell_of[k]] = saved[k];
      res = mg.evaluate(pot.u);
      accurate = true;
      continue;
    }
    accurate = false;
    res = res_new;
  }
  st.residual = res;
  st.iterations = steps;
  st.linear_iterations = linear;
}

}  // namespace

LogPotential solve_multigrid(const FreeMask& mask, Eigen::Vector2i goal, const PlanningOptions& opts,
                             SolveStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  LogPotential pot = goal_only_potential(mask, goal);
  const int w = mask.width;
  const std::size_t gi = std::size_t(goal.y()) * w + goal.x();
  // Cells valued in order of increasing U (Dijkstra with lazy deletion): the
  // goal's component, and the initial guess. Valuing the smallest U first keeps
  // a cell's guess consistent with its lowest neighbours, whichever way the
  // front reached them (a breadth-first order meets itself with jumps of tens
  // in U where a fast corridor front and a slow room front collide).
  const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  auto guess = [&](int c) {
    const int ix = c % w, iy = c / w;
    double mu = kInf, un[4];
    int m = 0, k = 0;
    for (int q = 0; q < 4; ++q) {
      const int jx = ix + d[q][0], jy = iy + d[q][1];
      un[q] = kInf;
      if (!mask.is_free(jx, jy)) continue;
      un[q] = pot.u[jy * w + jx];
      if (un[q] < kInf) mu = std::min(mu, un[q]), ++k;
      else ++m;
    }
    double s = 0;
    for (double v : un)
      if (v < kInf) s += std::exp(mu - v);
    const double ubar = mu - std::log(s / k);  // log-mean-exp of the valued neighbours
    const double ratio = m == 0 ? k / 4.0 : (2.0 - std::sqrt(std::max(0.0, 4.0 - double(m * k)))) / m;
    return ubar - std::log(ratio);
  };
  std::vector<int> order;
  std::vector<double> tentative(pot.u.size(), kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  heap.emplace(0.0, int(gi));
  tentative[gi] = 0;
  pot.u[gi] = kInf;
  while (!heap.empty()) {
    const auto [t, c] = heap.top();
    heap.pop();
    if (pot.u[c] < kInf || t != tentative[c]) continue;  // valued already, or a stale entry
    pot.u[c] = t;
    order.push_back(c);
    const int ix = c % w, iy = c / w;
    for (auto& q : d) {
      const int jx = ix + q[0], jy = iy + q[1];
      if (!mask.is_free(jx, jy)) continue;
      const int j = jy * w + jx;
      if (pot.u[j] < kInf) continue;
      tentative[j] = guess(j);
      heap.emplace(tentative[j], j);
    }
  }
  auto mg = std::make_shared<MultigridCache>();
  mg->build(mask, gi, order);
  SolveStats st;
  st.solver = "multigrid";
  st.unknowns = mg->cell_of.size();
  newton(*mg, opts, pot, st);
  pot.solver_cache = mg;
  st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = st;
  return pot;
}

SolveStats resolve_multigrid(const FreeMask& mask, const std::vector<Eigen::Vector2i>& newly_blocked,
                             const PlanningOptions& opts, LogPotential& pot) {
  const auto t0 = std::chrono::steady_clock::now();
  const int w = mask.width;
  auto mg = std::dynamic_pointer_cast<MultigridCache>(pot.solver_cache);
  const std::size_t gi = std::size_t(pot.goal.y()) * w + pot.goal.x();
  SolveStats st;
  if (!mg || mg->width != mask.width || mg->height != mask.height || mg->goal != gi) {
    pot = solve_multigrid(mask, pot.goal, opts, &st);
    st.fell_back = true;
    st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return st;
  }
  st.solver = "multigrid_warm";
  for (const auto& c : newly_blocked)
    if (mask.in_bounds(c.x(), c.y())) pot.u[std::size_t(c.y()) * w + c.x()] = kInf;
  // Reachability changes only if the new cells cut the map; a breadth-first
  // search over the still-active unknowns finds the cut-off ones.
  std::vector<std::uint8_t> reach(pot.u.size(), 0);
  std::vector<int> stack{int(gi)};
  reach[gi] = 1;
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    const int ix = c % w, iy = c / w;
    const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (auto& q : d) {
      const int jx = ix + q[0], jy = iy + q[1];
      if (!mask.is_free(jx, jy)) continue;
      const int j = jy * w + jx;
      if (!reach[j]) reach[j] = 1, stack.push_back(j);
    }
  }
  std::size_t unknowns = 0;
  for (std::size_t k = 0; k < mg->cell_of.size(); ++k) {
    const int c = mg->cell_of[k];
    mg->active[k] = reach[c] && mask.free[c];
    if (!mg->active[k]) pot.u[c] = kInf;
    unknowns += mg->active[k];
  }
  st.unknowns = unknowns;
  newton(*mg, opts, pot, st);
  st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace tagalong::planning
