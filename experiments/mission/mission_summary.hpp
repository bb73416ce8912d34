#pragma once
// What a closed-loop mission run leaves behind: trajectory.csv (per scan:
// time, phase, true pose, command, target truth and estimate), mission_map.png
// (the mission's own map with the robot's true path drawn in its frame), the
// map as map_server map.pgm + map.yaml, and
// summary.json, which is also returned; and a few lines for people.
#include <ostream>
#include <string>
#include <nlohmann/json.hpp>

#include "experiments/mission/closed_loop.hpp"

namespace tagalong::mission {

// `out_dir` empty: nothing written, the summary still returned.
nlohmann::json write_mission_outputs(const ClosedLoopResult& r, const robot::MissionOptions& o,
                                     const std::string& out_dir);
void print_mission_summary(std::ostream& os, const nlohmann::json& summary);

}  // namespace tagalong::mission
