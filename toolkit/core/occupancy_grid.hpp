#pragma once
// The one occupancy grid that io/, mapping/ and planning/ share.
// Cell (ix, iy) covers [origin + ix*res, origin + (ix+1)*res) in x and the same
// in y; iy = 0 is the bottom row (smallest y), as in ROS map_server. Pictures
// are written with y up, so row 0 of an image is iy = height-1.
#include <cmath>
#include <cstdint>
#include <vector>
#include <Eigen/Core>

namespace tagalong {

// floor(q) as a cell index. A coordinate beyond int's range (a user's 1e300,
// a NaN) saturates to an index off every grid instead of the undefined
// behaviour of the plain cast, so "off the map" is what the caller sees.
inline int floor_to_cell(double q) {
  constexpr double kFar = 1 << 30;  // larger than any grid's side (maps are limited far below)
  if (!(q >= -1.0)) return -1;       // also NaN
  if (q >= kFar) return int(kFar);
  return int(std::floor(q));
}

enum class Cell : std::uint8_t { Free = 0, Occupied = 1, Unknown = 2 };

struct OccupancyGrid {
  int width = 0, height = 0;
  double resolution_m = 0.05;
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // world position of cell (0,0)'s corner
  std::vector<Cell> cells;  // row-major, index iy * width + ix

  OccupancyGrid() = default;
  OccupancyGrid(int w, int h, double res, Cell fill = Cell::Unknown)
      : width(w), height(h), resolution_m(res), cells(std::size_t(w) * h, fill) {}

  bool in_bounds(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width && iy < height; }
  std::size_t index(int ix, int iy) const { return std::size_t(iy) * width + ix; }
  Cell at(int ix, int iy) const { return cells[index(ix, iy)]; }
  Cell& at(int ix, int iy) { return cells[index(ix, iy)]; }
  bool occupied(int ix, int iy) const { return !in_bounds(ix, iy) || at(ix, iy) == Cell::Occupied; }
  Eigen::Vector2d cell_center(int ix, int iy) const {
    return origin_m + resolution_m * Eigen::Vector2d(ix + 0.5, iy + 0.5);
  }
  // World point -> cell holding it (may be out of bounds).
  Eigen::Vector2i cell_of(const Eigen::Vector2d& p) const;
  std::size_t count(Cell c) const;
};

}  // namespace tagalong
