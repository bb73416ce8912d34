#include "planning/planning_options.hpp"

namespace tagalong::planning {

PlanningOptions PlanningOptions::from_yaml(const ConfigReader& cfg) {
  cfg.allow_only({"robot_radius_m", "unknown_is_obstacle", "solver", "residual_tol", "max_sweeps",
                  "sor_omega", "threads", "step_cells", "resolve_budget_per_cell",
                  "newton_max_steps", "newton_linear_rel", "newton_linear_iterations", "multigrid_method", "linear_max_iterations",
                  "linear_switch_residual", "resolve_near_field_residual",
                  "resolve_linear_max_iterations"});
  PlanningOptions o;
  cfg.get("robot_radius_m", o.robot_radius_m);
  cfg.get("unknown_is_obstacle", o.unknown_is_obstacle);
  const std::string solver = cfg.get_or<std::string>("solver", "multigrid");
  if (solver == "multigrid") o.solver = SolverKind::Multigrid;
  else if (solver == "direct") o.solver = SolverKind::Direct;
  else if (solver == "red_black_sor") o.solver = SolverKind::RedBlackSor;
  else cfg.fail("solver", "expected 'multigrid', 'direct' or 'red_black_sor', got '" + solver + "'");
  cfg.get("residual_tol", o.residual_tol);
  cfg.get("max_sweeps", o.max_sweeps);
  cfg.get("sor_omega", o.sor_omega);
  cfg.get("threads", o.threads);
  cfg.get("step_cells", o.step_cells);
  cfg.get("resolve_budget_per_cell", o.resolve_budget_per_cell);
  cfg.get("newton_max_steps", o.newton_max_steps);
  cfg.get("newton_linear_rel", o.newton_linear_rel);
  cfg.get("newton_linear_iterations", o.newton_linear_iterations);
  const std::string method = cfg.get_or<std::string>("multigrid_method", "linear");
  if (method == "linear") o.multigrid_method = MultigridMethod::Linear;
  else if (method == "newton") o.multigrid_method = MultigridMethod::Newton;
  else cfg.fail("multigrid_method", "expected 'linear' or 'newton', got '" + method + "'");
  cfg.get("linear_max_iterations", o.linear_max_iterations);
  cfg.get("linear_switch_residual", o.linear_switch_residual);
  cfg.get("resolve_near_field_residual", o.resolve_near_field_residual);
  cfg.get("resolve_linear_max_iterations", o.resolve_linear_max_iterations);
  if (!(o.robot_radius_m >= 0)) cfg.fail("robot_radius_m", "must be >= 0");
  if (!(o.residual_tol > 0 && o.residual_tol < 1)) cfg.fail("residual_tol", "must be in (0, 1)");
  if (o.max_sweeps < 1) cfg.fail("max_sweeps", "must be >= 1");
  if (!(o.sor_omega >= 1 && o.sor_omega < 2)) cfg.fail("sor_omega", "must be in [1, 2)");
  if (!(o.step_cells > 0 && o.step_cells <= 1)) cfg.fail("step_cells", "must be in (0, 1]");
  if (!(o.resolve_budget_per_cell > 0)) cfg.fail("resolve_budget_per_cell", "must be > 0");
  if (o.newton_max_steps < 1) cfg.fail("newton_max_steps", "must be >= 1");
  if (!(o.newton_linear_rel > 0 && o.newton_linear_rel < 1)) cfg.fail("newton_linear_rel", "must be in (0, 1)");
  if (!(o.linear_switch_residual > 0)) cfg.fail("linear_switch_residual", "must be > 0");
  if (o.linear_max_iterations < 1) cfg.fail("linear_max_iterations", "must be >= 1");
  if (!(o.resolve_near_field_residual >= 0)) cfg.fail("resolve_near_field_residual", "must be >= 0 (0: no near field)");
  if (o.resolve_linear_max_iterations < 1) cfg.fail("resolve_linear_max_iterations", "must be >= 1");
  if (o.newton_linear_iterations < 1) cfg.fail("newton_linear_iterations", "must be >= 1");
  return o;
}

}  // namespace tagalong::planning
