#pragma once
// Grid A*, 8-connected, diagonal cost sqrt 2, no corner cutting (a diagonal
// move needs both orthogonal neighbours free), as MovingAI defines the
// optimal_length of its scenarios: the optimal-length reference.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "planning/free_space.hpp"

namespace tagalong::planning {

struct GridPath {
  std::vector<Eigen::Vector2i> cells;  // start first, goal last
  double length_cells = 0;
};

// nullopt when start or goal is blocked / off the map or no path exists.
std::optional<GridPath> astar(const FreeMask& mask, Eigen::Vector2i start, Eigen::Vector2i goal);

}  // namespace tagalong::planning
