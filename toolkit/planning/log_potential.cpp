#include "planning/log_potential.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "planning/log_potential_near_field.hpp"

namespace tagalong::planning {

namespace {
constexpr double kLn4 = 1.3862943611198906;
}

double gauss_seidel_value(const FreeMask& mask, const LogPotential& pot, int ix, int iy) {
  const double n[4] = {pot.at(ix + 1, iy), pot.at(ix - 1, iy), pot.at(ix, iy + 1), pot.at(ix, iy - 1)};
  const double m = std::min(std::min(n[0], n[1]), std::min(n[2], n[3]));
  if (m == kInf) return kInf;
  double s = 0;
  for (double v : n) s += std::exp(m - v);  // exp(-inf) = 0 for blocked neighbours
  (void)mask;
  return kLn4 + m - std::log(s);
}

double max_residual(const FreeMask& mask, const LogPotential& pot) {
  double r = 0;
  for (int iy = 0; iy < mask.height; ++iy)
    for (int ix = 0; ix < mask.width; ++ix) {
      if (!mask.is_free(ix, iy) || (ix == pot.goal.x() && iy == pot.goal.y())) continue;
      const double u = pot.at(ix, iy), g = gauss_seidel_value(mask, pot, ix, iy);
      if (u == kInf && g == kInf) continue;
      r = std::max(r, std::abs(u - g));
    }
  return r;
}

LogPotential solve_potential(const FreeMask& mask, Eigen::Vector2i goal, const PlanningOptions& opts,
                             SolveStats* stats) {
  LogPotential pot;
  solve_potential_into(mask, goal, opts, pot, stats);
  return pot;
}

namespace {

// The direct solve when it meets the tolerance; RuntimeError otherwise. The
// LDL^T factor itself underflows in long corridors (fill entries are products
// of ~0.27 per cell), so the direct solve is not log-safe on mazes: say so
// instead of planning on a wrong field.
void solve_direct_checked(const FreeMask& mask, Eigen::Vector2i goal, const PlanningOptions& opts, LogPotential& out,
                          SolveStats* stats, const std::string& context) {
  SolveStats st;
  LogPotential pot = solve_direct(mask, goal, &st);
  if (!(st.residual <= opts.residual_tol))
    throw RuntimeError(context + "planning: the direct solve reached residual " + std::to_string(st.residual) +
                       " only (its factor underflows on long corridors)");
  if (stats) *stats = st;
  out = std::move(pot);
}

// The direct solve in place of a multigrid solve that failed with `why`.
// Why fall back: a robot that cannot plan home is worse than one that plans
// slowly, and the direct solve is exact wherever it does not underflow, which
// covers the open maps where Newton has failed so far.
SolveStats direct_fallback(const FreeMask& mask, Eigen::Vector2i goal, const PlanningOptions& opts, LogPotential& out,
                           const std::string& why, std::chrono::steady_clock::time_point t0) {
  SolveStats st;
  solve_direct_checked(mask, goal, opts, out, &st, why + "; then ");
  st.fell_back = true;
  st.fallback_reason = why;
  st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace

void solve_potential_into(const FreeMask& mask, Eigen::Vector2i goal, const PlanningOptions& opts, LogPotential& out,
                          SolveStats* stats) {
  switch (opts.solver) {
    case SolverKind::Direct: solve_direct_checked(mask, goal, opts, out, stats, ""); return;
    case SolverKind::RedBlackSor: out = solve_red_black_sor(mask, goal, opts, stats); return;
    case SolverKind::Multigrid: break;
  }
  const auto t0 = std::chrono::steady_clock::now();
  try {
    solve_multigrid_into(mask, goal, opts, out, stats);
    return;
  } catch (const RuntimeError& e) {
    const SolveStats st = direct_fallback(mask, goal, opts, out, e.what(), t0);
    if (stats) *stats = st;
  }
}

SolveStats resolve_warm(const FreeMask& mask, const std::vector<Eigen::Vector2i>& newly_blocked,
                        const PlanningOptions& opts, LogPotential& pot) {
  if (opts.solver == SolverKind::Multigrid) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      return resolve_multigrid(mask, newly_blocked, opts, pot);
    } catch (const RuntimeError& e) {
      return direct_fallback(mask, pot.goal, opts, pot, e.what(), t0);
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  SolveStats st;
  st.solver = "warm_worklist";
  if (pot.width != mask.width || pot.height != mask.height)
    throw InputError("", "potential", "re-solve on a map of another size");
  if (!mask.is_free(pot.goal.x(), pot.goal.y()))
    throw InputError("", "goal", "a new obstacle covers the goal cell");
  const int w = mask.width;
  for (const auto& c : newly_blocked) {
    if (!mask.in_bounds(c.x(), c.y())) continue;
    pot.u[std::size_t(c.y()) * w + c.x()] = kInf;
  }
  // A cut-off region keeps positive values under Gauss-Seidel for ever
  // (psi there only decays towards 0), so cells the change disconnected from
  // the goal are set to +inf first.
  const std::vector<int> comp = components(mask);
  const int goal_comp = comp[std::size_t(pot.goal.y()) * w + pot.goal.x()];
  std::vector<std::uint8_t> connected(pot.u.size(), 0);  // relax_above's flags
  std::size_t reachable = 0;
  for (std::size_t i = 0; i < pot.u.size(); ++i) {
    if (comp[i] != goal_comp) pot.u[i] = kInf;
    else connected[i] = 1, ++reachable;
  }
  // The multigrid re-solve's near-field relaxation, here to the stated tolerance.
  std::vector<int> ring(std::max<std::size_t>(1, reachable));
  const double budget = opts.resolve_budget_per_cell * double(std::max<std::size_t>(1, mask.count_free()));
  const RelaxStats rs =
      relax_above(mask, newly_blocked, opts.residual_tol, budget, connected.data(), ring.data(), ring.size(), pot);
  if (rs.exhausted) {
    SolveStats full;
    pot = solve_direct(mask, pot.goal, &full);
    st.fell_back = true;
  }
  st.iterations = rs.updates;
  st.unknowns = reachable ? reachable - 1 : 0;
  // Cells the work list never reached kept their neighbours and so their
  // residual from the previous solve; a full max_residual() pass would cost
  // as much as the re-solve itself.
  st.residual = st.fell_back ? max_residual(mask, pot) : rs.residual;
  st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

LogPotential goal_only_potential(const FreeMask& mask, Eigen::Vector2i goal) {
  LogPotential pot;
  reset_to_goal_only(mask, goal, pot);
  return pot;
}

void reset_to_goal_only(const FreeMask& mask, Eigen::Vector2i goal, LogPotential& pot) {
  if (!mask.is_free(goal.x(), goal.y())) throw InputError("", "goal", "the goal is off the map or inside an obstacle");
  pot.width = mask.width;
  pot.height = mask.height;
  pot.goal = goal;
  pot.u.assign(std::size_t(mask.width) * mask.height, kInf);
  pot.u[std::size_t(goal.y()) * mask.width + goal.x()] = 0;
}

}  // namespace tagalong::planning
