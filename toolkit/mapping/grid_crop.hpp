#pragma once
// The smallest sub-grid holding every known cell: the map of the outward way
// covers the beams' reach, and the planner's set-up grows with the grid.
#include "core/occupancy_grid.hpp"

namespace tagalong::mapping {

// Every cell that is not Unknown, plus `pad` cells; the grid itself when all
// of it is unknown.
OccupancyGrid crop_to_known(const OccupancyGrid& g, int pad = 5);

}  // namespace tagalong::mapping
