#include "experiments/sim/robot_motion.hpp"

#include <algorithm>
#include <cmath>

namespace tagalong::sim {

RobotMotion::RobotMotion(Pose2 start, RobotOptions o, OdometryNoise n, std::uint64_t seed)
    : pose_(start), odom_(0, 0, 0), o_(o), n_(n), rng_(seed) {
  trail_.push_back(start.translation());
  home_ = start.translation();
}

void RobotMotion::apply(double v_cmd, double w_cmd, double dt) {
  v_cmd = std::clamp(v_cmd, -o_.max_speed_mps, o_.max_speed_mps);
  w_cmd = std::clamp(w_cmd, -o_.max_turn_radps, o_.max_turn_radps);
  const double dv = o_.max_accel_mps2 * dt;
  v_ = std::clamp(v_cmd, v_ - dv, v_ + dv);
  w_ = w_cmd;
  // True motion: exact arc.
  auto arc = [](const Pose2& p, double v, double w, double dt) {
    const double th = p.theta_rad;
    if (std::abs(w) < 1e-9)
      return Pose2(p.x_m + v * dt * std::cos(th), p.y_m + v * dt * std::sin(th), th);
    const double r = v / w, th1 = th + w * dt;
    return Pose2(p.x_m + r * (std::sin(th1) - std::sin(th)), p.y_m - r * (std::cos(th1) - std::cos(th)),
                 wrap_angle(th1));
  };
  pose_ = arc(pose_, v_, w_, dt);
  // Odometry integrates the wheels: they slip (measured speed off by a random
  // and a systematic share) and the heading drifts.
  std::normal_distribution<double> N(0.0, 1.0);
  const double v_odo = v_ * (1.0 + n_.scale_error + n_.slip_sigma * N(rng_));
  const double w_odo = w_ * (1.0 + n_.turn_sigma * N(rng_)) + n_.drift_radps;
  odom_ = arc(odom_, v_odo, w_odo, dt);
  if (!returning_ && (pose_.translation() - trail_.back()).norm() > 0.05) trail_.push_back(pose_.translation());
}

void RobotMotion::step_follow(const Eigen::Vector2d* target, double dt) {
  if (!target) {
    apply(0, 0, dt);
    return;
  }
  const Eigen::Vector2d rel = pose_.inverse() * (*target);
  const double d = rel.norm(), bearing = std::atan2(rel.y(), rel.x());
  double v = o_.speed_gain * (d - o_.follow_distance_m);
  v = std::max(0.0, v) * std::max(0.0, std::cos(bearing));
  apply(v, o_.turn_gain * bearing, dt);
}

void RobotMotion::begin_return() {
  returning_ = true;
  trail_.push_back(pose_.translation());
  std::reverse(trail_.begin(), trail_.end());
  return_index_ = 0;
}

void RobotMotion::set_return_path(std::vector<Eigen::Vector2d> path) {
  if (path.empty()) return;
  returning_ = true;
  trail_ = std::move(path);
  return_index_ = 0;
}

bool RobotMotion::step_return(double dt) {
  if (!returning_) begin_return();
  // Pure pursuit on the reversed trail: aim at the first point beyond the lookahead.
  const Eigen::Vector2d p = pose_.translation();
  while (return_index_ + 1 < trail_.size() && (trail_[return_index_] - p).norm() < o_.return_lookahead_m)
    ++return_index_;
  const Eigen::Vector2d goal = trail_[return_index_];
  const bool last = return_index_ + 1 >= trail_.size();
  const double dist = (goal - p).norm();
  if (last && dist < 0.1) {
    apply(0, 0, dt);
    return true;
  }
  const Eigen::Vector2d rel = pose_.inverse() * goal;
  const double bearing = std::atan2(rel.y(), rel.x());
  double v = o_.max_speed_mps * std::max(0.0, std::cos(bearing));
  if (last) v = std::min(v, o_.speed_gain * dist);
  apply(v, o_.turn_gain * bearing, dt);
  return false;
}

}  // namespace tagalong::sim
