#pragma once
// A picture of one map: the log potential as a heat map, walls black, and
// every planner's path in its own colour with a legend.
#include <string>
#include <vector>

#include "experiments/planner_bench/grid_benchmark.hpp"
#include "planning/log_potential.hpp"

namespace tagalong {

void write_path_picture(const OccupancyGrid& grid, const planning::LogPotential& pot,
                        const std::vector<PlannerRun>& runs, const std::string& png_path);

}  // namespace tagalong
