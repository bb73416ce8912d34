#pragma once
// Everything the on-robot loop needs, built from one config: the tracker
// (section `tracking`, with `laser` and `hog`), the map (`mapping`), the
// return planner (`planning`), the controllers (`control`) and the loop's own
// choices (`mission`). Defaults are the paper's parameters where it gives them.
#include "control/control_options.hpp"
#include "core/config.hpp"
#include "mapping/mapping_options.hpp"
#include "planning/planning_options.hpp"
#include "robot/map_localizer.hpp"
#include "tracking/tracker_options.hpp"

namespace tagalong::robot {

// A laser return that lands in free space of the outward map on the way back
// is a new obstacle once the same cell was hit in `persist_scans` of the last
// `window_scans` scans (a walking person moves on; a parked cart stays; a
// few misses allow for range noise at cell edges), counted only within
// max_range_m and farther than wall_margin_m from any wall or unknown cell
// (dead-reckoning drift on the way back shifts walls by a few cells).
struct NewObstacleOptions {
  double max_range_m = 4.0;
  double wall_margin_m = 0.15;
  int persist_scans = 8;
  int window_scans = 10;  // at most 16
};

struct MissionOptions {
  tracking::TrackerOptions tracker;
  mapping::MappingOptions mapping;
  planning::PlanningOptions planning;
  control::ControlOptions control;
  NewObstacleOptions new_obstacles;
  // A new obstacle within the robot radius plus this of the path ahead
  // triggers the re-solve; farther ones wait for the next one.
  double new_obstacle_path_margin_m = 0.1;
  // On the way back each scan is aligned to a virtual scan of the map and
  // fused with the odometry (robot/map_localizer.hpp).
  bool localize_on_return = true;
  LocalizerOptions localize;
  // The robot's own footprint on the way out is known free (it drove there),
  // even where its forward-looking laser never traced the cells, e.g. home.
  double footprint_radius_m = 0.25;

  // `root`: the whole config (sections tracking, laser, hog, mapping,
  // planning, control, mission); missing sections take the defaults.
  static MissionOptions from_yaml(const ConfigReader& root);
};

}  // namespace tagalong::robot
