// Demo stage "simulate" (order 20): a small suite of simulated logs for the
// later stages (tracking, mapping), with a report section.
#include <filesystem>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <ostream>

#include "experiments/demo_stage.hpp"
#include "experiments/sim/bench_sim.hpp"
#include "experiments/sim/scenario_paths.hpp"
#include "experiments/sim/simulator.hpp"
#include "experiments/sim/suite.hpp"
#include "io/log_hdf5.hpp"

namespace tagalong {
namespace {
namespace fs = std::filesystem;

void run_sim_stage(DemoContext& ctx) {
  const fs::path dir = fs::path(ctx.out_dir) / "sim";
  const fs::path suite_dir = dir / "suite";
  fs::create_directories(suite_dir);
  std::vector<std::string> logs;
  const std::string scen = sim::default_scenarios_dir();
  std::string source;
  if (!scen.empty()) {
    sim::SuiteSpec suite = sim::load_suite((fs::path(scen) / "suite.yaml").string());
    suite.seed = ctx.seed;
    if (ctx.quick) suite.duration_scale = 0.3;
    logs = sim::simulate_suite(suite, ctx.quick ? 3 : 12, suite_dir.string(), ctx.threads, ctx.data_dir);
    source = (fs::path(scen) / "suite.yaml").string();
  } else {
    // No scenario files (an install without configs): the built-in corridor.
    const sim::Scenario s = sim::bench_scenario(ctx.quick ? 15.0 : 60.0);
    const std::string path = (suite_dir / "000-bench.h5").string();
    io::write_log_hdf5(sim::simulate(s, ctx.seed), path);
    logs.push_back(path);
    source = "built-in corridor with five people";
  }
  ctx.artifacts["sim_suite"] = suite_dir.string();
  ctx.artifacts["sim_log"] = logs.front();

  std::ostream& rep = *ctx.report;
  rep << "## Simulated logs\n\n"
      << logs.size() << " logs from " << source << " (seed " << ctx.seed << ") in `" << suite_dir.string()
      << "`; truth per scan: target and other people in the robot frame, beam owners, image boxes.\n\n"
      << "| log | family | scans | frames | people | target in laser | target in camera | other in view |\n"
      << "|---|---|---|---|---|---|---|---|\n";
  bool picture = false;
  for (const auto& p : logs) {
    const Log log = io::read_log_hdf5(p);
    std::size_t laser = 0, cam = 0, other = 0, people = 0;
    for (const auto& t : log.truth) {
      bool hit = false;
      for (auto o : t.beam_owner) hit = hit || o == 0;
      laser += hit;
      cam += t.target && t.target->box_w_px > 0;
      other += t.other_in_view;
      people = std::max(people, t.others.size() + (t.target ? 1 : 0));
    }
    const double n = std::max<std::size_t>(1, log.truth.size());
    const auto fam = log.info.attributes.count("family") ? log.info.attributes.at("family") : std::string("?");
    rep << "| " << fs::path(p).filename().string() << " | " << fam << " | " << log.scans.size() << " | "
        << log.frames.size() << " | " << people << " | " << std::fixed << std::setprecision(0) << 100 * laser / n
        << " % | " << 100 * cam / n << " % | " << 100 * other / n << " % |\n";
    if (!picture && !log.frames.empty()) {
      const cv::Mat img = cv::imdecode(log.frames[log.frames.size() / 2].data, cv::IMREAD_COLOR);
      if (!img.empty() && cv::imwrite((dir / "frame.png").string(), img)) picture = true;
    }
  }
  rep.unsetf(std::ios::fixed);
  if (picture) rep << "\n![a simulated camera frame](sim/frame.png)\n";
  rep << "\nRun `tagalong bench-sim` for the simulator's speed figures.\n\n";
}

DemoStageRegistrar reg{20, "simulate", run_sim_stage};

}  // namespace
}  // namespace tagalong
