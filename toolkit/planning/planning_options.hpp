#pragma once
// Parameters of the return planner (paper section 5). The paper names the
// Laplace potential method and nothing more; every number here is our choice
// and configs/paper.yaml (section `planning`) says why.
#include "core/config.hpp"

namespace tagalong::planning {

enum class SolverKind { Multigrid, Direct, RedBlackSor };
// How the multigrid solver handles the log-space equation: `Linear` solves its
// exact linear form in phi = exp(U0 - U) around the initial guess U0 (one
// hierarchy, one BiCGStab solve, a second round if rounding left residual);
// `Newton` is inexact Newton on F(U) = 0 (a Galerkin product and an exp/log
// pass per step).
enum class MultigridMethod { Linear, Newton };

struct PlanningOptions {
  double robot_radius_m = 0.25;     // obstacles are inflated by this much
  bool unknown_is_obstacle = true;  // never plan through unmapped cells
  SolverKind solver = SolverKind::Multigrid;
  // Stop when every free cell's relative residual |1 - (sum of neighbours)/(4 psi)|
  // (= the log-space change a Gauss-Seidel update would make) is below this.
  double residual_tol = 1e-6;
  int max_sweeps = 200000;        // red-black SOR: give up (RuntimeError) after this
  // Over-relaxation of the reference solver. 1 = red-black Gauss-Seidel, the
  // reference. No single omega suits a map: the optimum is ~1.07 in a
  // one-cell corridor and ~1.99 in a 512-cell room, and too large an omega
  // in a corridor makes the log-space iteration cycle instead of converge.
  double sor_omega = 1.0;
  int threads = 0;                // OpenMP threads for the SOR reference; 0 = default
  double step_cells = 0.5;        // gradient-descent step length
  // Warm re-solve: relax only where the residual exceeds the tolerance; fall back
  // to a full solve after this many cell updates per free cell.
  double resolve_budget_per_cell = 10.0;
  // Multigrid Newton: give up (RuntimeError) after this many Newton steps;
  // each step's linear solve stops at this relative residual.
  int newton_max_steps = 60;
  double newton_linear_rel = 1e-3;
  // BiCGStab iterations per Newton step (inexact Newton: with the K-cycle one
  // is cheaper overall than solving each step accurately).
  int newton_linear_iterations = 1;
  MultigridMethod multigrid_method = MultigridMethod::Linear;
  // Linear form: BiCGStab iterations per round before re-linearising.
  int linear_max_iterations = 100;
  // Linear form: Newton steps first until the residual is below this (the
  // linear form needs U0 good to O(1) in every cell).
  double linear_switch_residual = 1e-2;
  // Multigrid re-solve (linear form): first relax the log-space equation by
  // Gauss-Seidel around the new obstacle wherever a cell's residual exceeds
  // this, then solve the linear form over the map without Newton steps (see
  // log_potential_near_field.cpp). 0 = Newton steps first, as a cold solve does.
  double resolve_near_field_residual = 0.1;
  // ... whose linear form gives up after this many BiCGStab iterations (it
  // needs 3-12 where it works) for a full solve (see resolve_multigrid).
  int resolve_linear_max_iterations = 30;

  static PlanningOptions from_yaml(const ConfigReader& cfg);
};

}  // namespace tagalong::planning
