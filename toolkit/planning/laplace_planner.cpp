#include "planning/laplace_planner.hpp"

#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "planning/path_metrics.hpp"

namespace tagalong::planning {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::Ok: return "ok";
    case PlanStatus::StartInvalid: return "start_invalid";
    case PlanStatus::GoalInvalid: return "goal_invalid";
    case PlanStatus::NoPath: return "no_path";
    case PlanStatus::Stalled: return "stalled";
    case PlanStatus::SolverFailed: return "solver_failed";
  }
  return "?";
}

LaplacePlanner::LaplacePlanner(OccupancyGrid grid, PlanningOptions opts) : grid_(std::move(grid)), opts_(opts) {
  if (grid_.width < 0 || grid_.height < 0 || grid_.cells.size() != std::size_t(grid_.width) * grid_.height)
    throw InputError("", "map", "grid size does not match its cell count");
  if (!(grid_.resolution_m > 0) || !std::isfinite(grid_.resolution_m))
    throw InputError("", "map.resolution", "must be a positive number");
  mask_ = inflate(grid_, radius_cells(), opts_.unknown_is_obstacle);
  raw_mask_ = inflate(grid_, 0.0, opts_.unknown_is_obstacle);
}

PlanResult LaplacePlanner::plan(const Eigen::Vector2d& start_m, const Eigen::Vector2d& goal_m) {
  PlanResult r;
  if (!start_m.allFinite() || !goal_m.allFinite()) {
    r.status = !goal_m.allFinite() ? PlanStatus::GoalInvalid : PlanStatus::StartInvalid;
    r.message = "start or goal is not a finite point";
    return r;
  }
  const Eigen::Vector2d gc = to_cells(goal_m);
  const Eigen::Vector2i goal(floor_to_cell(gc.x()), floor_to_cell(gc.y()));
  if (!mask_.is_free(goal.x(), goal.y())) {
    r.status = PlanStatus::GoalInvalid;
    r.message = mask_.in_bounds(goal.x(), goal.y()) ? "the goal is inside an obstacle (inflated by the robot radius)"
                                                     : "the goal is off the map";
    return r;
  }
  SolveStats solve;
  if (!have_pot_ || pot_.goal != goal) {
    try {
      solve_potential_into(mask_, goal, opts_, pot_, &solve);  // reuses the previous goal's buffers
    } catch (const RuntimeError& e) {  // did not converge: a clean failure, not a wrong field
      have_pot_ = false;
      r.status = PlanStatus::SolverFailed;
      r.message = e.what();
      return r;
    }
    have_pot_ = true;
    last_solve_ = solve;
  } else {
    solve = last_solve_;
  }
  return descend_from(start_m, solve);
}

PlanResult LaplacePlanner::add_obstacles_and_replan(const std::vector<Eigen::Vector2i>& cells,
                                                    const Eigen::Vector2d& from_m) {
  if (!have_pot_) throw RuntimeError("planning: add_obstacles_and_replan before plan");
  std::vector<Eigen::Vector2i> newly;
  const int r = int(std::floor(radius_cells() + 1e-9));
  const double r2 = radius_cells() * radius_cells() + 1e-9;
  for (const auto& c : cells) {
    if (!grid_.in_bounds(c.x(), c.y())) continue;
    grid_.at(c.x(), c.y()) = Cell::Occupied;
    raw_mask_.free[grid_.index(c.x(), c.y())] = 0;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const int x = c.x() + dx, y = c.y() + dy;
        if (dx * dx + dy * dy > r2 || !mask_.is_free(x, y)) continue;
        mask_.free[std::size_t(y) * mask_.width + x] = 0;
        newly.emplace_back(x, y);
      }
  }
  PlanResult res;
  if (!mask_.is_free(pot_.goal.x(), pot_.goal.y())) {
    res.status = PlanStatus::GoalInvalid;
    res.message = "a new obstacle covers the goal";
    have_pot_ = false;
    return res;
  }
  try {
    last_solve_ = resolve_warm(mask_, newly, opts_, pot_);
  } catch (const RuntimeError& e) {
    have_pot_ = false;
    res.status = PlanStatus::SolverFailed;
    res.message = e.what();
    return res;
  }
  return descend_from(from_m, last_solve_);
}

PlanResult LaplacePlanner::descend_from(const Eigen::Vector2d& start_m, SolveStats solve) {
  PlanResult r;
  r.solve = solve;
  const Eigen::Vector2d sc = to_cells(start_m);
  const int sx = floor_to_cell(sc.x()), sy = floor_to_cell(sc.y());
  if (!mask_.is_free(sx, sy)) {
    r.status = PlanStatus::StartInvalid;
    r.message = mask_.in_bounds(sx, sy) ? "the start is inside an obstacle (inflated by the robot radius)"
                                        : "the start is off the map";
    return r;
  }
  if (!pot_.reachable(sx, sy)) {
    r.status = PlanStatus::NoPath;
    r.message = "no path: the start is not connected to the goal";
    return r;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Descent d = descend(mask_, pot_, sc, opts_.step_cells);
  r.descent_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (d.status != DescentStatus::Reached) {
    r.status = PlanStatus::Stalled;
    r.message = "the descent stalled (potential not converged?)";
    return r;
  }
  r.status = PlanStatus::Ok;
  const ClearanceField cf(raw_mask_);
  r.min_clearance_m = cf.min_clearance(d.points) * grid_.resolution_m;
  for (const auto& p : d.points) r.path_m.push_back(to_metres(p));
  r.length_m = path_length(d.points) * grid_.resolution_m;
  return r;
}

}  // namespace tagalong::planning
