// `tagalong bench-planners`: the Laplace planner against grid A* and OMPL's
// sampling planners on MovingAI maps and map_server maps (issue 7, item 6).
#include <CLI/CLI.hpp>
#include <iostream>
#include <sstream>

#include "core/command.hpp"
#include "experiments/planner_bench/grid_benchmark.hpp"
#include "experiments/planner_bench/planner_batch.hpp"

namespace tagalong {
namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

int run(const planner_batch::Options& o, bool json) {
  const planner_batch::BatchStats st = planner_batch::run_batch(o);
  const nlohmann::json summary = planner_batch::merge(o);
  std::cerr << "bench-planners: " << st.maps << " maps: " << st.run << " run, " << st.skipped
            << " already done (kept), " << st.failed << " failed this run";
  if (!summary["failed"].empty()) std::cerr << "; " << summary["failed"].size() << " without a result (see summary.md)";
  std::cerr << "\n";
  if (json) std::cout << nlohmann::json{{"rows", summary["rows"]}, {"failed", summary["failed"]}}.dump(2) << "\n";
  else std::cout << "wrote " << o.out << "/summary.md\n";
  return 0;
}

CommandRegistrar reg{"bench-planners", "Laplace planner vs grid A* and OMPL planners on grid maps",
                     [](CLI::App& sub) {
                       auto o = std::make_shared<planner_batch::Options>();
                       auto planners = std::make_shared<std::string>();
                       auto json = std::make_shared<bool>(false);
                       std::string names;
                       for (const auto& n : bench_planner_names()) names += (names.empty() ? "" : ",") + n;
                       sub.add_option("--maps", o->maps, "Folder of MovingAI .map and/or map_server .yaml maps (searched recursively; set = subfolder)")->required();
                       sub.add_option("--scen", o->scen, "Folder of .map.scen files (default: beside each map)");
                       sub.add_option("--per-map", o->per_map, "Problems per map (the scenario's longest)")->capture_default_str();
                       sub.add_option("--maps-per-set", o->maps_per_set, "Maps per set (first by name; 0 = every map)")->capture_default_str();
                       sub.add_option("--time-limit", o->time_limit_s, "Seconds per OMPL attempt")->capture_default_str();
                       sub.add_option("--motion-step", o->motion_step_cells, "OMPL motion-check step, cells")->capture_default_str();
                       sub.add_option("--robot-radius", o->robot_radius_m, "Robot radius on metric maps, m")->capture_default_str();
                       sub.add_option("--planners", *planners, "Comma-separated planners to run (default: all of " + names + "; A* always runs as the yardstick)");
                       sub.add_option("--jobs", o->jobs, "Maps run at once, each in its own process (times are then measured under that load)")->capture_default_str();
                       sub.add_option("--config", o->config, "YAML with a planning section");
                       sub.add_option("--seed", o->seed, "Seed (each map's streams derive from it and the map's name)")->capture_default_str();
                       sub.add_option("--out", o->out, "Output folder (a rerun with the same options skips the maps it finished)")->required();
                       sub.add_flag("--json", *json, "Print the summary as JSON");
                       return [o, planners, json] {
                         o->planners = split_list(*planners);
                         return run(*o, *json);
                       };
                     }};

}  // namespace
}  // namespace tagalong
