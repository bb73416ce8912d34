#include "control/path_follower.hpp"

#include <algorithm>
#include <cmath>

namespace tagalong::control {

void PathFollower::set_path(std::vector<Eigen::Vector2d> path) {
  path_ = std::move(path);
  index_ = 0;
  arrived_ = false;
}

Twist PathFollower::command(const Pose2& robot) {
  if (path_.empty() || arrived_) return {};
  const Eigen::Vector2d p = robot.translation();
  while (index_ + 1 < path_.size() && (path_[index_] - p).norm() < o_.return_lookahead_m) ++index_;
  const Eigen::Vector2d aim = path_[index_];
  const bool last = index_ + 1 >= path_.size();
  const double dist = (aim - p).norm();
  if (last && dist < o_.goal_tolerance_m) {
    arrived_ = true;
    return {};
  }
  const Eigen::Vector2d rel = robot.inverse() * aim;
  const double bearing = std::atan2(rel.y(), rel.x());
  Twist t;
  t.v_mps = o_.max_speed_mps * std::max(0.0, std::cos(bearing));
  if (last) t.v_mps = std::min(t.v_mps, o_.speed_gain * dist);
  t.w_radps = o_.turn_gain * bearing;
  return t;
}

}  // namespace tagalong::control
