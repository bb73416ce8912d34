// Demo stage "mission" (order 60): the whole mission in closed loop with the
// simulator (return_obstacle: a bin appears on the way back): the tracker
// with the demo's model follows the person, the outward map is built, the
// Laplace potential is planned on it, and the robot drives home round the new
// bin, re-solving when it appears.
#include <filesystem>
#include <iostream>

#include "core/error.hpp"
#include "experiments/demo_stage.hpp"
#include "experiments/mission/closed_loop.hpp"
#include "experiments/mission/mission_summary.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sim/scenario_paths.hpp"
#include "vision/boosted_classifier.hpp"

namespace tagalong {
namespace {
namespace fs = std::filesystem;

void run_mission_stage(DemoContext& ctx) {
  const std::string scen = sim::default_scenarios_dir();
  std::ostream& rep = *ctx.report;
  rep << "## The whole mission in closed loop (sections 3-5)\n\n";
  if (scen.empty()) {
    rep << "Skipped: no scenario files (configs/scenarios) found.\n\n";
    std::cerr << "[mission] skipped: no scenario files\n";
    return;
  }
  const sim::Scenario s = sim::load_scenario((fs::path(scen) / "return_obstacle.yaml").string());
  robot::MissionOptions o;
  std::shared_ptr<const BoostedModel> model;
  const auto m = ctx.artifacts.find("model");
  if (m != ctx.artifacts.end() && fs::exists(m->second)) model = std::make_shared<const BoostedModel>(load_model(m->second));
  else o.tracker.cues.on[tracking::kH] = false;
  mission::ClosedLoopOptions lo;
  lo.data_dir = ctx.data_dir;
  const auto r = mission::run_closed_loop(s, ctx.seed, o, model, lo);
  const fs::path out = fs::path(ctx.out_dir) / "mission";
  const nlohmann::json j = mission::write_mission_outputs(r, o, out.string());
  rep << "Scenario `" << s.file << "`: the robot follows the person (" << o.tracker.cues.name()
      << ", the code a robot runs: `toolkit/robot`), builds the map of the outward way, plans home on the Laplace "
         "potential of that map and drives back; a bin appears on the way back, the laser finds it and the "
         "potential is re-solved. The simulator moves the robot by the mission's commands.\n\n```\n";
  mission::print_mission_summary(rep, j);
  rep << "```\n\n![the mission's map and the robot's true path](mission/mission_map.png)\n\n";
  std::cerr << "[mission] " << robot::to_string(r.phase) << ", home error " << r.home_error_m << " m, "
            << r.stats.replan_ms.size() << " re-plans\n";
}

DemoStageRegistrar reg{60, "mission", run_mission_stage};

}  // namespace
}  // namespace tagalong
