#pragma once
// Exact 2-D ray casting in an occupancy grid: Amanatides-Woo traversal (the
// walls are the occupied cell squares), skipping open space by jumps of the
// precomputed Chebyshev distance to the nearest wall (cv::distanceTransform).
// The simulator casts its laser with it; the robot casts virtual scans of its
// map with it to localise on the way back.
#include <cstdint>
#include <vector>

#include "core/occupancy_grid.hpp"

namespace tagalong::mapping {

struct GridHit {
  double t_m;       // distance along the ray; max range when nothing was hit
  bool hit;
  bool x_face;      // the ray entered the cell through a face of constant x
};

class GridRayCaster {
 public:
  // Occupied and Unknown cells stop rays; outside the grid nothing does.
  explicit GridRayCaster(const OccupancyGrid& grid);
  // (dx, dy) must be a unit vector for t to be a distance.
  GridHit cast(double ox, double oy, double dx, double dy, double max_range_m) const;
  const OccupancyGrid& grid() const { return grid_; }

 private:
  OccupancyGrid grid_;
  int pw_ = 0, ph_ = 0;             // padded size (one border cell each side)
  std::vector<std::uint8_t> occ_;   // 0 free, 1 wall, 2 outside
  std::vector<std::uint8_t> jump_;  // Chebyshev distance to the nearest non-free cell, in cells
};

}  // namespace tagalong::mapping
