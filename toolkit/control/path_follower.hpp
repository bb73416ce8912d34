#pragma once
// Pure pursuit along a path (the way back): aim at the first path point
// farther than the lookahead, full speed slowed by the bearing, and on the
// last point in proportion to the distance; arrived within goal_tolerance_m
// of the path's end.
#include <cstddef>
#include <vector>
#include <Eigen/Core>

#include "control/control_options.hpp"
#include "control/twist.hpp"
#include "core/pose2.hpp"

namespace tagalong::control {

class PathFollower {
 public:
  explicit PathFollower(ControlOptions o = {}) : o_(o) {}
  // Robot end first, goal last (world or map frame, as the poses given to
  // command()). Replacing the path (a re-plan) starts from its first point.
  void set_path(std::vector<Eigen::Vector2d> path_m);
  // Unlimited command toward the path; zero once arrived or without a path.
  Twist command(const Pose2& robot);
  bool has_path() const { return !path_.empty(); }
  bool arrived() const { return arrived_; }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  std::size_t aim_index() const { return index_; }

 private:
  ControlOptions o_;
  std::vector<Eigen::Vector2d> path_;
  std::size_t index_ = 0;
  bool arrived_ = false;
};

}  // namespace tagalong::control
