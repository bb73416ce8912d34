#pragma once
// One 2-D grid problem run by every planner: grid A* (the optimal-length
// reference, run directly) and, through ompl::tools::Benchmark, the Laplace
// planner beside OMPL's RRT, RRTConnect, RRT*, Informed RRT*, PRM* and BIT*.
// Every final path is judged against the grid here, at fine resolution.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/occupancy_grid.hpp"
#include "planning/planning_options.hpp"

namespace tagalong {

struct BenchProblem {
  std::string set, map_name;
  const OccupancyGrid* grid = nullptr;
  Eigen::Vector2i start, goal;  // cells
  double optimal_length_m = 0;  // 8-connected optimum (A*; equals the scenario's)
};

struct PlannerRun {
  std::string planner;  // laplace, astar, rrt, rrtconnect, rrtstar, informed_rrtstar, prmstar, bitstar
  bool success = false;
  std::string failure;  // why not, when !success
  std::string note;     // laplace: how its potential was solved when not as configured (a fallback)
  double length_m = 0, clearance_m = 0, time_ms = 0;
  double replan_ms = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector2d> path_m;
};

struct BenchSettings {
  double time_limit_s = 1.0;
  double range_cells = 0;  // RRT-family step; 0 = 5 % of the map's diagonal (at least 4 cells)
  // OMPL's motion check step. At half a cell a straight segment can clip a
  // wall's corner between two checks (and then fails our fine judgement).
  double motion_step_cells = 0.25;
  std::uint64_t seed = 1;
  planning::PlanningOptions laplace;
  // The planners to run and report (bench_planner_names(); empty = all). A*
  // runs in any case: it gives the optimum every length is divided by.
  std::vector<std::string> planners;
};

// The planner names in report order.
const std::vector<std::string>& bench_planner_names();

// Seeds OMPL's random streams for this process. OMPL takes one seed per
// process, before its first random number: later calls (and calls after OMPL
// drew a number) change nothing and return false. run_problem seeds with its
// own settings' seed when nothing did before.
bool seed_ompl(std::uint64_t seed);

// Runs the selected planners once on `p`; writes OMPL's benchmark log to `log_path`
// (Planner Arena reads it) and the OMPL planners' settings into `settings`.
std::vector<PlannerRun> run_problem(const BenchProblem& p, const BenchSettings& s, const std::string& log_path,
                                    nlohmann::json* settings);

}  // namespace tagalong
