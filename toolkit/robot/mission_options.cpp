#include "robot/mission_options.hpp"

#include <cmath>
#include <utility>

namespace tagalong::robot {

MissionOptions MissionOptions::from_yaml(const ConfigReader& root) {
  MissionOptions o;
  o.tracker = tracking::TrackerOptions::from_yaml(root);
  o.mapping = mapping::MappingOptions::from_yaml(root.child("mapping"));
  o.planning = planning::PlanningOptions::from_yaml(root.child("planning"));
  o.control = control::ControlOptions::from_yaml(root.child("control"));
  const ConfigReader m = root.child("mission");
  m.allow_only({"new_obstacle_max_range_m", "new_obstacle_wall_margin_m", "new_obstacle_persist_scans",
                "new_obstacle_window_scans", "new_obstacle_path_margin_m",
                "footprint_radius_m", "localize_on_return", "localize_max_correction_m",
                "localize_max_correction_deg", "localize_max_range_m", "localize_odometry_sigma_rel",
                "localize_heading_drift_degps", "localize_match_covariance_scale", "localize_gate_chi2"});
  m.get("new_obstacle_max_range_m", o.new_obstacles.max_range_m);
  m.get("new_obstacle_wall_margin_m", o.new_obstacles.wall_margin_m);
  m.get("new_obstacle_persist_scans", o.new_obstacles.persist_scans);
  m.get("new_obstacle_window_scans", o.new_obstacles.window_scans);
  m.get("new_obstacle_path_margin_m", o.new_obstacle_path_margin_m);
  m.get("footprint_radius_m", o.footprint_radius_m);
  m.get("localize_on_return", o.localize_on_return);
  LocalizerOptions& l = o.localize;
  double max_deg = l.max_correction_rad * 180.0 / M_PI, drift_degps = l.heading_drift_radps * 180.0 / M_PI;
  m.get("localize_max_correction_m", l.max_correction_m);
  m.get("localize_max_correction_deg", max_deg);
  m.get("localize_max_range_m", l.max_range_m);
  m.get("localize_odometry_sigma_rel", l.odometry_sigma_rel);
  m.get("localize_heading_drift_degps", drift_degps);
  m.get("localize_match_covariance_scale", l.match_covariance_scale);
  m.get("localize_gate_chi2", l.gate_chi2);
  l.max_correction_rad = max_deg * M_PI / 180.0;
  l.heading_drift_radps = drift_degps * M_PI / 180.0;
  for (const auto& [key, v] : {std::pair<const char*, double>{"localize_max_correction_m", l.max_correction_m},
                               {"localize_max_correction_deg", max_deg},
                               {"localize_max_range_m", l.max_range_m},
                               {"localize_odometry_sigma_rel", l.odometry_sigma_rel},
                               {"localize_heading_drift_degps", drift_degps},
                               {"localize_match_covariance_scale", l.match_covariance_scale},
                               {"localize_gate_chi2", l.gate_chi2}})
    if (!(v > 0) || !std::isfinite(v)) m.fail(key, "must be a positive number");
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
  // A half-width, not a map: 1e9 m overflowed the cell count of the footprint's disc.
  if (!(o.footprint_radius_m >= 0 && o.footprint_radius_m <= 5))
    m.fail("footprint_radius_m", "must be in [0, 5] m (the robot's half-width)");
  return o;
}

}  // namespace tagalong::robot
