#pragma once
// The way back with the real planner (toolkit/planning LaplacePlanner): the
// robot plans home on the map it knows (walls plus the obstacles present at
// time t_s, the simulator passes the start), descends the potential by pure pursuit, and when
// a beam of its laser lands on an obstacle that is not in that map, writes
// the obstacle in and re-plans from where it is. Deterministic.
#include <string>
#include <vector>
#include <Eigen/Core>

#include "core/laser_scan.hpp"
#include "core/pose2.hpp"
#include "experiments/sim/world.hpp"
#include "planning/laplace_planner.hpp"

namespace tagalong::sim {

class ReturnPlanner {
 public:
  ReturnPlanner(const World& world, double t_s, const Eigen::Vector2d& home_m);
  // A path from `from_m` home, or empty (then `message` says why).
  std::vector<Eigen::Vector2d> plan(const Eigen::Vector2d& from_m);
  // True when this scan saw an obstacle new to the map; `path` is then the new plan.
  bool sees_new_obstacle(const LaserScan& scan, const Pose2& robot_world, double t_s, std::vector<Eigen::Vector2d>& path);

  std::string message;
  int plans = 0;

 private:
  std::vector<Eigen::Vector2i> cells_of(const Obstacle& o) const;
  const World& world_;
  Eigen::Vector2d home_;
  std::vector<bool> known_;
  planning::LaplacePlanner planner_;
};

// "x,y;x,y;..." every ~0.1 m along a path, for the log's attributes.
std::string path_text(const std::vector<Eigen::Vector2d>& path);

}  // namespace tagalong::sim
