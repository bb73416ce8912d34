#pragma once
// The robot's runtime loop: one sensor frame in, one velocity command out
// (a ROS node is a thin shell over it; `tagalong mission` closes the loop
// with the simulator).
//  - Follow: the three-cue tracker (section 3) finds the person and the follow
//    law keeps the distance; every frame is kept for the map.
//  - Return (begin_return(): the user's "go home"): the outward map (section
//    4) is built once from the kept frames, the Laplace potential (section 5)
//    planned home on it, and pure pursuit drives the path; the pose is dead
//    reckoning corrected scan by scan against the map
//    (robot/map_localizer.hpp). A new obstacle (robot/new_obstacles.hpp) is
//    written into the map and the potential re-solved from its last state.
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "control/path_follower.hpp"
#include "control/twist.hpp"
#include "core/camera_model.hpp"
#include "core/laser_scan.hpp"
#include "core/log.hpp"
#include "planning/laplace_planner.hpp"
#include "robot/map_localizer.hpp"
#include "robot/mission_options.hpp"
#include "robot/new_obstacles.hpp"
#include "robot/outward_map.hpp"
#include "tracking/region_scorer.hpp"
#include "tracking/tracker.hpp"

namespace tagalong::robot {

struct SensorFrame {
  LaserScan scan;
  std::optional<Pose2> odometry;  // the base's dead reckoning at the scan
  const cv::Mat* bgr = nullptr;   // the latest camera image (BGR), if any
};

enum class MissionPhase { Idle, Follow, Return, Home, Failed };
const char* to_string(MissionPhase p);

struct MissionStats {
  std::size_t frames_followed = 0, frames_returned = 0;
  int losses = 0, recoveries = 0;
  double map_ms = 0;                // building the outward map (CPU of this thread)
  planning::PlanResult first_plan;  // the plan home
  std::vector<double> replan_ms;    // each re-solve + descent after a new obstacle on the way ahead
  std::size_t new_obstacle_cells = 0;
  std::vector<Eigen::Vector2d> new_obstacles_m;  // centres of those cells, map frame
  std::size_t frames_localized = 0;  // return frames whose pose the map corrected
};

class Mission {
 public:
  // `hog`: needed when the tracker's cues include H.
  Mission(MissionOptions o, std::optional<CameraModel> camera, std::shared_ptr<tracking::RegionScorer> hog);

  // Before following: the person is at `target_base_m` in this frame.
  void start(const SensorFrame& f, const Eigen::Vector2d& target_base_m);
  // One frame; `dt_s` since the last one. The command is within the base's
  // limits. Idle, Home and Failed give zero.
  control::Twist step(const SensorFrame& f, double dt_s);
  // Maps the outward way and plans home; false (phase Failed, message()) when
  // there is no plan. Only while following.
  bool begin_return();

  MissionPhase phase() const { return phase_; }
  const std::string& message() const { return message_; }
  const tracking::FrameResult* last_track() const { return last_ ? &*last_ : nullptr; }
  // Return phase: the robot in the map frame, the map, the planner, the path.
  const Pose2& pose_in_map() const { return pose_; }
  const OutwardMap* outward_map() const { return map_ ? &*map_ : nullptr; }
  const planning::LaplacePlanner* planner() const { return planner_ ? &*planner_ : nullptr; }
  const std::vector<Eigen::Vector2d>& path() const { return follower_.path(); }
  const MissionStats& stats() const { return stats_; }
  const Log& recorded() const { return rec_; }
  const MissionOptions& options() const { return o_; }

 private:
  void record(const SensorFrame& f);
  control::Twist limited(const control::Twist& cmd, double dt_s);
  void fail(std::string why);
  bool blocks_path(const std::vector<Eigen::Vector2i>& cells) const;

  MissionOptions o_;
  tracking::Tracker tracker_;
  MissionPhase phase_ = MissionPhase::Idle;
  std::string message_;
  std::optional<tracking::FrameResult> last_;
  std::optional<Pose2> prev_odom_;
  bool all_odometry_ = true;
  Log rec_;
  std::vector<std::vector<Eigen::Vector2d>> people_;  // per recorded scan, base frame
  std::optional<OutwardMap> map_;
  std::optional<planning::LaplacePlanner> planner_;
  std::optional<NewObstacleDetector> detector_;
  std::optional<MapLocalizer> localizer_;
  std::vector<Eigen::Vector2i> pending_;  // new obstacle cells not yet in the planner's map
  control::PathFollower follower_;
  Pose2 odom_prev_, pose_;
  control::Twist cmd_;
  MissionStats stats_;
};

}  // namespace tagalong::robot
