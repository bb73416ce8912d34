#pragma once
// The mission in closed loop with the simulator: the simulated base drives by
// the commands of robot::Mission (the code a robot runs), whose tracker sees
// the simulated laser and camera; the way back is planned on the map the
// mission built, not on the simulator's world. Deterministic for a seed.
#include <memory>
#include <string>
#include <vector>

#include "core/pose2.hpp"
#include "experiments/sim/scenario.hpp"
#include "robot/mission.hpp"
#include "vision/boosted_classifier.hpp"

namespace tagalong::mission {

struct ClosedLoopOptions {
  std::string data_dir;       // ../shared/data for INRIA cut-outs and trajectories; may be ""
  bool camera = true;         // render images (needed by the H and C cues)
  double extra_s = 60.0;      // time allowed beyond the scenario's duration for the way back
};

struct LoopFrame {
  double t_s = 0;
  Pose2 robot_world;                 // true pose
  std::string phase;
  bool target_seen = false;          // the target exists and is in the scanner's field of view
  Eigen::Vector2d target_base_m{0, 0};
  Eigen::Vector2d estimate_base_m{0, 0};
  bool estimate = false;             // following: the tracker's estimate (not lost)
  double v_mps = 0, w_radps = 0;     // the command
  Pose2 belief_world;                // where the mission thinks it is (return phase), in world axes
};

struct ClosedLoopResult {
  robot::MissionPhase phase = robot::MissionPhase::Idle;
  std::string message;
  std::vector<LoopFrame> frames;
  double return_start_s = -1, return_end_s = -1;
  Pose2 home_world, end_world;
  double home_error_m = 0;           // true end position to the true start
  double follow_error_mean_m = 0;    // tracker estimate vs truth while following, target in view
  double follow_distance_mean_m = 0; // true robot-target distance while following, target in view
  std::size_t follow_frames_in_view = 0;
  robot::MissionStats stats;
  OccupancyGrid map;                 // the mission's map with the new obstacles (map frame)
  std::vector<Eigen::Vector2d> final_path_m;
  Pose2 map_to_world;                // map frame -> world (the robot's start pose)
};

ClosedLoopResult run_closed_loop(const sim::Scenario& s, std::uint64_t seed, const robot::MissionOptions& o,
                                 std::shared_ptr<const BoostedModel> model, const ClosedLoopOptions& lo);

}  // namespace tagalong::mission
