#pragma once
// The map of the outward way from what the robot recorded while following
// (paper section 4): odometry corrected by ICP, a log-odds grid with moving
// objects removed and the tracked people masked, cropped to the known area.
// The robot's own footprint along the way is free: it drove there, even where
// its forward-looking laser never traced the cells (home, behind the start).
#include <vector>
#include <Eigen/Core>

#include "core/log.hpp"
#include "core/occupancy_grid.hpp"
#include "mapping/trajectory_builder.hpp"
#include "robot/mission_options.hpp"

namespace tagalong::robot {

struct OutwardMap {
  OccupancyGrid grid;                    // odometry frame of the first scan
  mapping::TrajectoryResult trajectory;  // one pose per recorded scan, same frame
  std::size_t moving_cells = 0;          // removed as moving objects
};

// `people_base[k]`: where the tracker saw people at scan k (base frame).
OutwardMap build_outward_map(const Log& recorded, const std::vector<std::vector<Eigen::Vector2d>>& people_base,
                             const MissionOptions& o);

}  // namespace tagalong::robot
