#pragma once
// The planner's view of a map: a mask of cells the robot's centre may occupy
// (obstacles inflated by the robot radius, unknown cells blocked) and the
// 4-connected component that holds the goal.
#include <cstdint>
#include <vector>

#include "core/occupancy_grid.hpp"

namespace tagalong::planning {

struct FreeMask {
  int width = 0, height = 0;
  std::vector<std::uint8_t> free;  // 1 = free, row-major iy * width + ix
  bool in_bounds(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width && iy < height; }
  bool is_free(int ix, int iy) const { return in_bounds(ix, iy) && free[std::size_t(iy) * width + ix]; }
  std::size_t count_free() const;
};

// Cells whose centre is within `radius_cells` of an obstacle cell's centre
// become blocked (a disc; radius 0 keeps the map as it is). Any radius, up
// to one beyond the map, costs the same (a distance transform).
FreeMask inflate(const OccupancyGrid& grid, double radius_cells, bool unknown_is_obstacle = true);

// Label of each free cell's 4-connected component (-1 for blocked cells).
// 4-connectivity equals MovingAI's 8-connectivity without corner cutting.
std::vector<int> components(const FreeMask& mask);

}  // namespace tagalong::planning
