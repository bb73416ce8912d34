#pragma once
// The simulated Pioneer 3: a differential-drive base that follows the true
// target with a pursuit law (the tracker-driven loop comes later), can drive
// back along its own path, and reports odometry with wheel slip and drift.
#include <vector>

#include "core/pose2.hpp"
#include "core/rng.hpp"

namespace tagalong::sim {

struct RobotOptions {
  double max_speed_mps = 0.4;      // Pioneer 3, the paper's 400 mm/s
  double max_turn_radps = 1.0;     // our choice; the paper gives none
  double max_accel_mps2 = 0.5;     // our choice
  double follow_distance_m = 1.5;  // our choice: the paper follows at "a distance"
  double speed_gain = 0.8;         // v = k (d - d_follow)
  double turn_gain = 1.5;          // w = k * bearing
  double return_lookahead_m = 0.5; // pure pursuit on the way back
  double wheel_base_m = 0.33;      // Pioneer 3-DX
};

struct OdometryNoise {
  double slip_sigma = 0.02;        // relative wheel speed error, per step (white)
  double scale_error = 0.0;        // systematic wheel-radius error (e.g. 0.01 = +1 %)
  double drift_radps = 0.002;      // constant heading drift
  double turn_sigma = 0.02;        // relative turn-rate error, per step
};

class RobotMotion {
 public:
  RobotMotion(Pose2 start, RobotOptions o, OdometryNoise n, std::uint64_t seed);
  // One control step of dt toward the target at `target_world` (when known);
  // none = brake to a stop.
  void step_follow(const Eigen::Vector2d* target_world, double dt_s);
  // One step back along the recorded path (reversed); true when home.
  bool step_return(double dt_s);
  void begin_return();
  // Replaces the way back by a planned path (robot end first, home last).
  void set_return_path(std::vector<Eigen::Vector2d> path);
  const Eigen::Vector2d& home() const { return home_; }

  const Pose2& pose() const { return pose_; }
  const Pose2& odometry() const { return odom_; }
  double v_mps() const { return v_; }
  double w_radps() const { return w_; }
  const RobotOptions& options() const { return o_; }

 private:
  void apply(double v_cmd, double w_cmd, double dt_s);
  Pose2 pose_, odom_;
  double v_ = 0, w_ = 0;
  RobotOptions o_;
  OdometryNoise n_;
  Rng rng_;
  std::vector<Eigen::Vector2d> trail_;  // true positions, for the way back (then the way back itself)
  Eigen::Vector2d home_;
  std::size_t return_index_ = 0;
  bool returning_ = false;
};

}  // namespace tagalong::sim
