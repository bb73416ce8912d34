#pragma once
// The bench-planners batch: every planner on the problems of every map, one
// result file per map (written under a temporary name and renamed), so a
// killed batch keeps the maps it finished and a rerun skips them; then a merge
// into the summary tables (CSV, Markdown, JSON) and the per-run CSV.
//
// Each map runs in a child process of its own. Why: OMPL seeds its random
// streams once per process, so in one process a map's OMPL numbers would
// depend on which maps ran before it (and a resumed batch would not reproduce
// an uninterrupted one); in its own process a map's numbers depend only on the
// seed and the map. It also keeps a crash inside a planner to that map.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tagalong::planner_batch {

struct Options {
  std::string maps, scen, out, config;
  int per_map = 5;
  int maps_per_set = 1;  // 0 = every map
  double time_limit_s = 1.0;
  double motion_step_cells = 0.25;
  double robot_radius_m = 0.25;  // for metric (map_server) maps; MovingAI maps use 0
  std::uint64_t seed = 1;
  std::vector<std::string> planners;  // empty = all (bench_planner_names())
  int jobs = 1;                       // maps run at once
};

struct MapEntry {
  std::string set, name, path;
};

// The maps below o.maps (.map and map_server .yaml), the first
// o.maps_per_set of each set (subfolder) by path; InputError when none.
std::vector<MapEntry> find_maps(const Options& o);

// The digest of everything that changes a map's result (options, the
// planning section of the config): a result file with another is redone.
std::string options_digest(const Options& o);

// Result file of one map.
std::string result_path(const Options& o, const MapEntry& m);

struct BatchStats {
  std::size_t maps = 0, run = 0, skipped = 0, failed = 0;
};
// Runs the maps without a finished result file (failed ones are retried).
// InputError for bad options or config, before any map runs.
BatchStats run_batch(const Options& o);

// Reads the result files of the maps and writes out/summary.{csv,md,json},
// out/runs.csv and out/settings.json; returns
// {"rows": [{"planner", "set", "problems", "success", "length_ratio_mean",
// "clearance_min_mean", "time_ms_median", "replan_ms_median"}],
//  "failed": [{"map", "error"}]}.
nlohmann::json merge(const Options& o);

}  // namespace tagalong::planner_batch
