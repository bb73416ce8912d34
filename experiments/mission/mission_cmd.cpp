// `tagalong mission SCENARIO --out DIR`: the whole mission in closed loop
// with the simulator: follow the person with the tracker, map the outward
// way, plan home on that map and drive back, re-planning around new
// obstacles. Writes trajectory.csv, mission_map.png and summary.json.
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/command.hpp"
#include "experiments/mission/closed_loop.hpp"
#include "experiments/mission/mission_summary.hpp"
#include "experiments/paths.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/tracking/track_run.hpp"

namespace tagalong {
namespace {

struct MissionCmd {
  std::string scenario, config, model, data, out;
  std::uint64_t seed = 0;
  bool seed_given = false, no_camera = false, json = false;
  double extra_s = 60.0;
};

int run_mission_cmd(const MissionCmd& c) {
  const sim::Scenario s = sim::load_scenario(c.scenario);
  const track::RunOptions run = track::load_run_options(c.config, c.model);
  const ConfigReader root = c.config.empty() ? ConfigReader::empty() : ConfigReader::load(c.config);
  robot::MissionOptions o = robot::MissionOptions::from_yaml(root);
  o.tracker = run.tracker;  // with H dropped when there is no model
  mission::ClosedLoopOptions lo;
  lo.data_dir = c.data.empty() ? default_data_dir() : c.data;
  lo.camera = !c.no_camera;
  lo.extra_s = c.extra_s;
  if (c.no_camera && (o.tracker.cues.has(tracking::kH) || o.tracker.cues.has(tracking::kC)))
    std::cerr << "note: --no-camera: the H and C cues see no image\n";
  const auto res = mission::run_closed_loop(s, c.seed_given ? c.seed : s.seed, o, run.model, lo);
  const nlohmann::json summary = mission::write_mission_outputs(res, o, c.out);
  if (c.json) std::cout << summary.dump(2) << "\n";
  else mission::print_mission_summary(std::cout, summary);
  return res.phase == robot::MissionPhase::Home ? 0 : 1;
}

CommandRegistrar reg{"mission", "Follow, map, plan home and return, in closed loop with the simulator",
                     [](CLI::App& sub) {
                       auto c = std::make_shared<MissionCmd>();
                       sub.add_option("scenario", c->scenario, "Scenario file (configs/scenarios/*.yaml)")->required();
                       sub.add_option("--config", c->config, "Config (sections tracking, mapping, planning, control, mission)");
                       sub.add_option("--model", c->model, "Classifier model for the H cue (tagalong train)");
                       sub.add_option("--data", c->data, "Shared data folder (INRIA cut-outs, trajectories)");
                       sub.add_option("--seed", c->seed, "Seed (default: the scenario's)")->each([c](const std::string&) { c->seed_given = true; });
                       sub.add_option("--extra-s", c->extra_s, "Time allowed beyond the scenario's duration for the way back (s)")->capture_default_str();
                       sub.add_flag("--no-camera", c->no_camera, "No images (the L cue alone sees the person)");
                       sub.add_option("--out", c->out, "Output folder")->required();
                       sub.add_flag("--json", c->json, "Print the summary as JSON");
                       return [c] { return run_mission_cmd(*c); };
                     }};

}  // namespace
}  // namespace tagalong
