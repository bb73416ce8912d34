#pragma once
// The Laplace planner behind OMPL's planner interface, so that
// ompl::tools::Benchmark runs it beside OMPL's own planners. OMPL types are
// only forward-declared here (OMPL stays in experiments/ .cpp files); the
// state space must be a 2-D RealVectorStateSpace in the grid's metres.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "core/occupancy_grid.hpp"
#include "planning/laplace_planner.hpp"

namespace ompl::base {
class Planner;
class SpaceInformation;
}  // namespace ompl::base

namespace tagalong {

std::shared_ptr<ompl::base::Planner> make_ompl_laplace_planner(
    const std::shared_ptr<ompl::base::SpaceInformation>& si, const OccupancyGrid& grid,
    const planning::PlanningOptions& opts);

// For a planner made above: its last (unsimplified) path in metres and the
// LaplacePlanner that made it (nullptr before a solve, or if `p` is another
// planner).
planning::LaplacePlanner* ompl_laplace_last(ompl::base::Planner& p, std::vector<Eigen::Vector2d>* path_m);

}  // namespace tagalong
