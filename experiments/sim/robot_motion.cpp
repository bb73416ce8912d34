#include "experiments/sim/robot_motion.hpp"

#include <algorithm>
#include <cmath>

#include "control/follow_controller.hpp"
#include "control/unicycle.hpp"
#include "control/velocity_limits.hpp"

namespace tagalong::sim {

RobotMotion::RobotMotion(Pose2 start, RobotOptions o, OdometryNoise n, std::uint64_t seed)
    : pose_(start), odom_(0, 0, 0), o_(o), n_(n), rng_(seed), follower_(o) {
  trail_.push_back(start.translation());
  home_ = start.translation();
}

void RobotMotion::drive(const control::Twist& cmd, double dt) {
  const control::Twist t = control::limit_twist(o_, cmd, {v_, w_}, dt);
  v_ = t.v_mps;
  w_ = t.w_radps;
  pose_ = control::drive_arc(pose_, v_, w_, dt);
  // Odometry integrates the wheels: they slip (measured speed off by a random
  // and a systematic share) and the heading drifts.
  std::normal_distribution<double> N(0.0, 1.0);
  const double v_odo = v_ * (1.0 + n_.scale_error + n_.slip_sigma * N(rng_));
  const double w_odo = w_ * (1.0 + n_.turn_sigma * N(rng_)) + n_.drift_radps;
  odom_ = control::drive_arc(odom_, v_odo, w_odo, dt);
  if (!returning_ && (pose_.translation() - trail_.back()).norm() > 0.05) trail_.push_back(pose_.translation());
}

void RobotMotion::step_follow(const Eigen::Vector2d* target, double dt) {
  drive(target ? control::follow_command(o_, pose_.inverse() * (*target)) : control::Twist{}, dt);
}

void RobotMotion::begin_return() {
  returning_ = true;
  trail_.push_back(pose_.translation());
  std::reverse(trail_.begin(), trail_.end());
  follower_.set_path(trail_);
}

void RobotMotion::set_return_path(std::vector<Eigen::Vector2d> path) {
  if (path.empty()) return;
  returning_ = true;
  follower_.set_path(std::move(path));
}

bool RobotMotion::step_return(double dt) {
  if (!returning_) begin_return();
  drive(follower_.command(pose_), dt);
  return follower_.arrived();
}

}  // namespace tagalong::sim
