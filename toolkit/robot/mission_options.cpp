#include "robot/mission_options.hpp"

#include <cmath>

namespace tagalong::robot {

MissionOptions MissionOptions::from_yaml(const ConfigReader& root) {
  MissionOptions o;
  o.tracker = tracking::TrackerOptions::from_yaml(root);
  o.mapping = mapping::MappingOptions::from_yaml(root.child("mapping"));
  o.planning = planning::PlanningOptions::from_yaml(root.child("planning"));
  o.control = control::ControlOptions::from_yaml(root.child("control"));
  const ConfigReader m = root.child("mission");
  m.allow_only({"new_obstacle_max_range_m", "new_obstacle_wall_margin_m", "new_obstacle_persist_scans", "new_obstacle_window_scans", "new_obstacle_path_margin_m",
                "footprint_radius_m", "localize_on_return", "localize_max_correction_m",
                "localize_max_correction_deg", "localize_max_range_m"});
  m.get("new_obstacle_max_range_m", o.new_obstacles.max_range_m);
  m.get("new_obstacle_wall_margin_m", o.new_obstacles.wall_margin_m);
  m.get("new_obstacle_persist_scans", o.new_obstacles.persist_scans);
  m.get("new_obstacle_window_scans", o.new_obstacles.window_scans);
  m.get("new_obstacle_path_margin_m", o.new_obstacle_path_margin_m);
  m.get("footprint_radius_m", o.footprint_radius_m);
  m.get("localize_on_return", o.localize_on_return);
  m.get("localize_max_correction_m", o.localize_max_correction_m);
  m.get("localize_max_correction_deg", o.localize_max_correction_deg);
  m.get("localize_max_range_m", o.localize_max_range_m);
  if (!(o.localize_max_range_m > 0) || !std::isfinite(o.localize_max_range_m))
    m.fail("localize_max_range_m", "must be a positive number");
  if (!(o.localize_max_correction_m > 0) || !std::isfinite(o.localize_max_correction_m))
    m.fail("localize_max_correction_m", "must be a positive number");
  if (!(o.localize_max_correction_deg > 0) || !std::isfinite(o.localize_max_correction_deg))
    m.fail("localize_max_correction_deg", "must be a positive number");
  if (!(o.new_obstacles.max_range_m > 0) || !std::isfinite(o.new_obstacles.max_range_m))
    m.fail("new_obstacle_max_range_m", "must be a positive number");
  if (!(o.new_obstacles.wall_margin_m >= 0) || !std::isfinite(o.new_obstacles.wall_margin_m))
    m.fail("new_obstacle_wall_margin_m", "must be >= 0");
  if (o.new_obstacles.window_scans < 1 || o.new_obstacles.window_scans > 16)
    m.fail("new_obstacle_window_scans", "must be in [1, 16]");
  if (o.new_obstacles.persist_scans < 1 || o.new_obstacles.persist_scans > o.new_obstacles.window_scans)
    m.fail("new_obstacle_persist_scans", "must be in [1, new_obstacle_window_scans]");
  if (!(o.new_obstacle_path_margin_m >= 0) || !std::isfinite(o.new_obstacle_path_margin_m))
    m.fail("new_obstacle_path_margin_m", "must be >= 0");
  if (!(o.footprint_radius_m >= 0) || !std::isfinite(o.footprint_radius_m))
    m.fail("footprint_radius_m", "must be >= 0");
  return o;
}

}  // namespace tagalong::robot
