#pragma once
// The return planner of section 5 as one object: a map, a goal (the start of
// the outward trip), the log potential to it, and the descent path from the
// robot's position; new obstacles are written in and the potential is
// re-converged from its previous state.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/occupancy_grid.hpp"
#include "planning/gradient_path.hpp"
#include "planning/log_potential.hpp"
#include "planning/planning_options.hpp"

namespace tagalong::planning {

enum class PlanStatus { Ok, StartInvalid, GoalInvalid, NoPath, Stalled, SolverFailed };
const char* to_string(PlanStatus s);

struct PlanResult {
  PlanStatus status = PlanStatus::NoPath;
  std::string message;                  // why, when status != Ok
  std::vector<Eigen::Vector2d> path_m;  // world metres
  double length_m = 0;
  double min_clearance_m = 0;           // to the map's obstacles (not inflated)
  SolveStats solve;                     // the (re-)solve this result used
  double descent_ms = 0;
  bool ok() const { return status == PlanStatus::Ok; }
};

class LaplacePlanner {
 public:
  LaplacePlanner(OccupancyGrid grid, PlanningOptions opts = {});

  // Solves the potential to `goal_m` (cached while the goal cell and map stay
  // the same) and descends it from `start_m`. Never throws for a bad start or
  // goal or a missing path: the status says which.
  PlanResult plan(const Eigen::Vector2d& start_m, const Eigen::Vector2d& goal_m);
  // Writes `cells` (grid indices) as occupied, inflates them, re-converges the
  // potential from its previous state and descends again from `from_m`.
  PlanResult add_obstacles_and_replan(const std::vector<Eigen::Vector2i>& cells, const Eigen::Vector2d& from_m);

  const OccupancyGrid& grid() const { return grid_; }
  const FreeMask& mask() const { return mask_; }
  const LogPotential& potential() const { return pot_; }
  bool has_potential() const { return have_pot_; }
  const SolveStats& last_solve() const { return last_solve_; }  // of the potential in use
  const PlanningOptions& options() const { return opts_; }
  double radius_cells() const { return opts_.robot_radius_m / grid_.resolution_m; }

  Eigen::Vector2d to_cells(const Eigen::Vector2d& p_m) const { return (p_m - grid_.origin_m) / grid_.resolution_m; }
  Eigen::Vector2d to_metres(const Eigen::Vector2d& p_c) const { return grid_.origin_m + p_c * grid_.resolution_m; }

 private:
  PlanResult descend_from(const Eigen::Vector2d& start_m, SolveStats solve);

  OccupancyGrid grid_;
  PlanningOptions opts_;
  FreeMask mask_;        // inflated
  FreeMask raw_mask_;    // not inflated, for clearance
  LogPotential pot_;
  SolveStats last_solve_;
  bool have_pot_ = false;
};

}  // namespace tagalong::planning
