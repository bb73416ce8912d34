#include "core/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>

namespace tagalong {

Eigen::Vector2i OccupancyGrid::cell_of(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d q = (p - origin_m) / resolution_m;
  return {floor_to_cell(q.x()), floor_to_cell(q.y())};
}

std::size_t OccupancyGrid::count(Cell c) const {
  return std::size_t(std::count(cells.begin(), cells.end(), c));
}

}  // namespace tagalong
