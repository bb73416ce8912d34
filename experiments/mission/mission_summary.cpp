#include "experiments/mission/mission_summary.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "experiments/mapping/map_builder.hpp"
#include "io/map_io.hpp"

namespace tagalong::mission {
namespace fs = std::filesystem;

nlohmann::json write_mission_outputs(const ClosedLoopResult& r, const robot::MissionOptions& o,
                                     const std::string& out_dir) {
  nlohmann::json j;
  j["phase"] = robot::to_string(r.phase);
  j["message"] = r.message;
  j["home_error_m"] = r.home_error_m;
  j["return_start_s"] = r.return_start_s;
  j["return_end_s"] = r.return_end_s;
  j["follow_frames"] = r.stats.frames_followed;
  j["follow_frames_in_view"] = r.follow_frames_in_view;
  j["follow_error_mean_m"] = r.follow_error_mean_m;
  j["follow_distance_mean_m"] = r.follow_distance_mean_m;
  j["follow_distance_set_m"] = o.control.follow_distance_m;
  j["losses"] = r.stats.losses;
  j["recoveries"] = r.stats.recoveries;
  j["map_ms"] = r.stats.map_ms;
  j["map_cells"] = {r.map.width, r.map.height};
  j["plan_status"] = planning::to_string(r.stats.first_plan.status);
  j["plan_ms"] = r.stats.first_plan.solve.time_ms + r.stats.first_plan.descent_ms;
  j["plan_length_m"] = r.stats.first_plan.length_m;
  j["replans"] = r.stats.replan_ms.size();
  j["replan_ms"] = r.stats.replan_ms;
  j["new_obstacle_cells"] = r.stats.new_obstacle_cells;
  j["cues"] = o.tracker.cues.name();
  auto& cells = j["new_obstacles_world_m"] = nlohmann::json::array();
  for (const auto& p : r.stats.new_obstacles_m) {
    const Eigen::Vector2d w = r.map_to_world * p;
    cells.push_back({w.x(), w.y()});
  }
  if (out_dir.empty()) return j;
  fs::create_directories(out_dir);
  const fs::path d(out_dir);
  {
    std::ofstream f(d / "trajectory.csv");
    f << "t_s,phase,x_m,y_m,theta_rad,v_mps,w_radps,target_seen,target_x_m,target_y_m,estimate,estimate_x_m,estimate_y_m,belief_x_m,belief_y_m,belief_theta_rad\n";
    f << std::setprecision(6);
    for (const auto& l : r.frames)
      f << l.t_s << "," << l.phase << "," << l.robot_world.x_m << "," << l.robot_world.y_m << ","
        << l.robot_world.theta_rad << "," << l.v_mps << "," << l.w_radps << "," << int(l.target_seen) << ","
        << l.target_base_m.x() << "," << l.target_base_m.y() << "," << int(l.estimate) << ","
        << l.estimate_base_m.x() << "," << l.estimate_base_m.y() << "," << l.belief_world.x_m << ","
        << l.belief_world.y_m << "," << l.belief_world.theta_rad << "\n";
    if (!f) throw RuntimeError((d / "trajectory.csv").string() + ": cannot write");
  }
  if (r.map.width > 0) {
    // The true path drawn in the mission's map frame: where the map and the
    // truth disagree, the drawing shows the mapping error.
    std::vector<Pose2> in_map;
    const Pose2 world_to_map = r.map_to_world.inverse();
    for (const auto& l : r.frames) in_map.push_back(world_to_map * l.robot_world);
    write_map_with_trajectory(r.map, in_map, (d / "mission_map.png").string());
    io::write_map_server(r.map, (d / "map.yaml").string());
  }
  std::ofstream f(d / "summary.json");
  f << j.dump(2) << "\n";
  if (!f) throw RuntimeError((d / "summary.json").string() + ": cannot write");
  return j;
}

void print_mission_summary(std::ostream& os, const nlohmann::json& j) {
  auto num = [&j](const char* k, int digits = 3) {
    std::ostringstream t;
    t << std::setprecision(digits) << j[k].get<double>();
    return t.str();
  };
  os << "mission: " << j["phase"].get<std::string>();
  if (!j["message"].get<std::string>().empty()) os << " (" << j["message"].get<std::string>() << ")";
  os << "\n  follow (" << j["cues"].get<std::string>() << "): " << j["follow_frames"] << " frames, estimate error "
     << num("follow_error_mean_m") << " m mean, distance " << num("follow_distance_mean_m") << " m (set "
     << num("follow_distance_set_m") << "), losses " << j["losses"] << ", recoveries " << j["recoveries"]
     << "\n  map " << j["map_cells"][0] << " x " << j["map_cells"][1] << " cells in " << num("map_ms") << " ms; plan "
     << j["plan_status"].get<std::string>() << " " << num("plan_length_m") << " m in " << num("plan_ms") << " ms; "
     << j["replans"] << " re-plans, " << j["new_obstacle_cells"] << " new obstacle cells"
     << "\n  home error " << num("home_error_m") << " m (return " << num("return_start_s", 4) << " -> "
     << num("return_end_s", 4) << " s)\n";
}

}  // namespace tagalong::mission
