#pragma once
// The simulated Pioneer 3: a differential-drive base that follows the true
// target with toolkit/control's follow law (`tagalong mission` closes the
// loop through the tracker instead), can drive back along its own path, and
// reports odometry with wheel slip and drift.
#include <vector>

#include "control/control_options.hpp"
#include "control/path_follower.hpp"
#include "control/twist.hpp"
#include "core/pose2.hpp"
#include "core/rng.hpp"

namespace tagalong::sim {

// The follow and return laws are toolkit/control's, the code the robot runs;
// the simulated base adds its wheel base.
struct RobotOptions : control::ControlOptions {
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
  // One step of an outside command (the mission's), within the base's limits.
  void drive(const control::Twist& cmd, double dt_s);

 private:
  Pose2 pose_, odom_;
  double v_ = 0, w_ = 0;
  RobotOptions o_;
  OdometryNoise n_;
  Rng rng_;
  std::vector<Eigen::Vector2d> trail_;  // true positions, for the way back
  control::PathFollower follower_;
  Eigen::Vector2d home_;
  bool returning_ = false;
};

}  // namespace tagalong::sim
