#pragma once
// The harmonic (Laplace) potential of section 5, stored in log space.
//
// Why log space: the harmonic function psi with psi = 1 at the goal and
// psi = 0 on obstacles and the map border decays geometrically along narrow
// passages (by 2 - sqrt 3 = 0.268 per cell in a one-cell-wide corridor).
// Stored as phi = 1 - psi in double, phi is exactly 1.0 thirty cells down such
// a corridor; stored as psi it underflows to 0 after ~550 cells (2^-1074), and
// the gradient a descent follows is then exactly zero. We store
//     U = -ln psi      (0 at the goal, +inf on obstacles / unreachable cells)
// which is a monotone function of the harmonic field (same level sets, same
// descent directions, no local minima) and stays representable on any map
// (about -1.32 per cell in a 1-wide corridor: a 10^6-cell maze is U ~ 1.3e6).
// The solvers never form psi in double either (see log_potential_direct.cpp
// and log_potential_sor.cpp for how each one keeps the range).
//
// Convergence is judged by one relative residual for all solvers: for each
// free cell, |U - U_gs| where U_gs = ln 4 - ln sum_{4 neighbours} exp(-U_j) is
// the value a Gauss-Seidel update would give; this equals, to first order,
// |1 - (sum of neighbours' psi) / (4 psi)|, the residual of the 5-point
// Laplace equation relative to the cell's own value.
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "planning/free_space.hpp"
#include "planning/planning_options.hpp"

namespace tagalong::planning {

constexpr double kInf = std::numeric_limits<double>::infinity();

// State a solver keeps with its potential so that a re-solve can reuse it
// (the multigrid hierarchy). Shared between copies; a solver that finds none,
// or one for another map or goal, builds it again.
struct SolverCache {
  virtual ~SolverCache() = default;
};

struct LogPotential {
  int width = 0, height = 0;
  Eigen::Vector2i goal{0, 0};
  std::vector<double> u;  // -ln psi per cell, row-major; +inf where blocked or unreachable
  double at(int ix, int iy) const {
    return (ix < 0 || iy < 0 || ix >= width || iy >= height) ? kInf : u[std::size_t(iy) * width + ix];
  }
  bool reachable(int ix, int iy) const { return at(ix, iy) < kInf; }
  std::shared_ptr<SolverCache> solver_cache;  // may be null
};

struct SolveStats {
  std::string solver;        // "direct", "red_black_sor", "warm_worklist", "multigrid", "multigrid_warm"
  double residual = 0;       // max relative residual at the end (see above)
  long iterations = 0;       // sweeps (SOR), cell updates (worklist), 1 (direct), Newton steps (multigrid)
  long linear_iterations = 0;  // multigrid: BiCGStab iterations over all Newton steps and linear rounds
  long linear_rounds = 0;      // multigrid: solves of the linear form that were kept (0: Newton alone)
  std::size_t unknowns = 0;  // free cells connected to the goal, goal excluded
  double time_ms = 0;
  // Multigrid only: where time_ms went (wall ms). The initial guess and the
  // hierarchy's set-up (0 in a re-solve, which keeps both), a re-solve's
  // near-field relaxation and the evaluate after it, the Newton steps and the
  // linear form's rounds (each with its evaluations and Galerkin products).
  // What a benchmark needs to say which part a faster solve must cut.
  double guess_ms = 0, setup_ms = 0, near_field_ms = 0, newton_ms = 0, linear_ms = 0;
  bool fell_back = false;    // warm re-solve gave up and did a full solve, or the multigrid solve failed (below)
  std::string fallback_reason;  // why the multigrid solver's answer was not used ("" when it was)
};

// The Gauss-Seidel value of free cell (ix, iy) from its 4 neighbours.
double gauss_seidel_value(const FreeMask& mask, const LogPotential& pot, int ix, int iy);
// Max relative residual over free non-goal cells.
double max_residual(const FreeMask& mask, const LogPotential& pot);

// Full solves. The goal must be a free cell (InputError otherwise).
// All cells at +inf but the goal at 0; InputError if the goal is not free.
// The starting state of every solver.
LogPotential goal_only_potential(const FreeMask& mask, Eigen::Vector2i goal);
// The same into `pot` (its vectors keep their capacity; its solver_cache is kept).
void reset_to_goal_only(const FreeMask& mask, Eigen::Vector2i goal, LogPotential& pot);
LogPotential solve_direct(const FreeMask& mask, Eigen::Vector2i goal, SolveStats* stats = nullptr);
LogPotential solve_red_black_sor(const FreeMask& mask, Eigen::Vector2i goal, const PlanningOptions& opts,
                                 SolveStats* stats = nullptr);
// The fast solver: Newton on the log-space equation with a multigrid-
// preconditioned linear solve per step (see log_potential_multigrid.cpp).
LogPotential solve_multigrid(const FreeMask& mask, Eigen::Vector2i goal, const PlanningOptions& opts,
                             SolveStats* stats = nullptr);
// The same into `pot`, reusing its storage and, when no copy of `pot` shares
// it, its solver's buffers: a planner's later solves on a map of the same
// size touch no fresh memory (on this kind of machine fresh pages cost more
// than the arithmetic of a solve).
void solve_multigrid_into(const FreeMask& mask, Eigen::Vector2i goal, const PlanningOptions& opts, LogPotential& pot,
                          SolveStats* stats = nullptr);
// The configured solver. When the multigrid solver fails (its Newton
// iteration stalls: measured on 6 of 620 MovingAI problems, e.g.
// cities/Denver_0_256 with the goal in a corner), the direct solve takes over
// (SolveStats::fell_back, fallback_reason); RuntimeError only when that
// does not reach the residual either (it underflows on long corridors).
LogPotential solve_potential(const FreeMask& mask, Eigen::Vector2i goal, const PlanningOptions& opts,
                             SolveStats* stats = nullptr);
void solve_potential_into(const FreeMask& mask, Eigen::Vector2i goal, const PlanningOptions& opts, LogPotential& pot,
                          SolveStats* stats = nullptr);

// Re-converges `pot` after `mask` gained blocked cells (`newly_blocked`), from
// its previous values: cells are relaxed (log-space Gauss-Seidel) only where
// their residual exceeds the tolerance, spreading outward from the change.
// Falls back to a full solve when the change is not local (budget exceeded).
// With the multigrid solver, on the kept hierarchy: log-space Gauss-Seidel
// around the new cells until no residual exceeds
// opts.resolve_near_field_residual, then the linear form over the map; a full
// solve if the linear form fails, and Newton steps then the linear form (as a
// cold solve) when the near field does not apply (switched off, or more cells
// to relax than its budget). No heap allocation when the hierarchy is kept (tested).
SolveStats resolve_multigrid(const FreeMask& mask, const std::vector<Eigen::Vector2i>& newly_blocked,
                             const PlanningOptions& opts, LogPotential& pot);
// The work-list re-solve (the multigrid one when opts.solver is Multigrid).
SolveStats resolve_warm(const FreeMask& mask, const std::vector<Eigen::Vector2i>& newly_blocked,
                        const PlanningOptions& opts, LogPotential& pot);

}  // namespace tagalong::planning
