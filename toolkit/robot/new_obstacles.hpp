#pragma once
// New obstacles on the way back (paper section 5: "when an obstacle that was
// not there on the way out appears, the potential is re-solved"): laser
// returns landing in the outward map's free space, kept only when they stay.
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <vector>
#include <Eigen/Core>

#include "core/laser_scan.hpp"
#include "core/occupancy_grid.hpp"
#include "core/pose2.hpp"
#include "robot/mission_options.hpp"

namespace tagalong::robot {

class NewObstacleDetector {
 public:
  // `map`: the outward map the planner started from (its free space is what
  // "was not there" means).
  NewObstacleDetector(const OccupancyGrid& map, NewObstacleOptions opt);
  // Cells of `map` that became new obstacles with this scan, taken with the
  // robot base at `robot_in_map`; each cell is reported once.
  std::vector<Eigen::Vector2i> update(const LaserScan& scan, const Pose2& robot_in_map);
  std::size_t reported() const { return reported_.size(); }

 private:
  OccupancyGrid map_;
  NewObstacleOptions opt_;
  std::vector<float> clearance_m_;               // distance to the nearest non-free cell
  std::unordered_map<std::size_t, std::uint16_t> history_;  // cell -> bit k: hit k scans ago
  std::unordered_set<std::size_t> reported_;
};

}  // namespace tagalong::robot
