// Demo stage "track" (order 30): a small cue ablation on the simulated suite
// (or, without one, on a few synthetic scenes made here) and a report section.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "experiments/demo_stage.hpp"
#include "experiments/tracking/ablation.hpp"
#include "experiments/tracking/synthetic_scene.hpp"
#include "io/log_hdf5.hpp"

namespace tagalong {
namespace {

namespace fs = std::filesystem;

// Three short scenes with a distractor: beside, crossing, and in look-alike colours.
void make_scenes(const std::string& dir, int scans) {
  fs::create_directories(dir);
  for (int k = 0; k < 3; ++k) {
    synth::SceneOptions s;
    s.scans = scans;
    s.seed = std::uint64_t(100 + k);
    synth::Person t;
    t.start_m = {1.8, -0.2};
    t.vel_mps = {0.4, 0.0};
    synth::Person o;
    o.id = 1;
    o.start_m = k == 1 ? Eigen::Vector2d(2.6, 1.2) : Eigen::Vector2d(2.4, 0.8);
    o.vel_mps = k == 1 ? Eigen::Vector2d(0.2, -0.3) : Eigen::Vector2d(0.3, 0.0);
    o.shirt_bgr = k == 2 ? cv::Scalar(50, 50, 190) : cv::Scalar(200, 140, 30);
    s.people = {t, o};
    Log log = synth::make_log(s);
    log.info.name = std::string("synthetic-") + (k == 0 ? "beside" : k == 1 ? "crossing" : "lookalike");
    log.info.attributes["family"] = k == 0 ? "beside" : k == 1 ? "crossing" : "lookalike";
    io::write_log_hdf5(log, (fs::path(dir) / (log.info.name + ".h5")).string());
  }
}

void run_stage(DemoContext& ctx) {
  const fs::path out = fs::path(ctx.out_dir) / "track";
  ablation::Options o;
  std::string source;
  if (auto it = ctx.artifacts.find("sim_suite"); it != ctx.artifacts.end() && fs::is_directory(it->second)) {
    o.logs_dir = it->second;
    source = "the simulated suite (" + it->second + ")";
  } else {
    o.logs_dir = (out / "logs").string();
    make_scenes(o.logs_dir, ctx.quick ? 15 : 40);
    source = "three synthetic scenes made by this stage (no simulated suite in this demo run)";
  }
  if (auto it = ctx.artifacts.find("model"); it != ctx.artifacts.end() && fs::exists(it->second)) o.model = it->second;
  o.out_dir = (out / "ablation").string();
  o.threads = ctx.threads;
  o = ablation::options_from_config(ablation::default_config(), o);
  o.seed = ctx.seed;
  if (o.model.empty()) o.subsets = {tracking::CueSet::parse("L"), tracking::CueSet::parse("C"), tracking::CueSet::parse("L+C")};
  const auto st = ablation::run_batch(o);
  std::string md;
  ablation::merge(o, &md);
  ctx.artifacts["ablation"] = o.out_dir;
  if (ctx.report) {
    *ctx.report << "## Person tracking: cue ablation\n\n"
                << "The three-cue tracker (range pattern L, HOG H, colour C; PCA fusion, particle filter) over "
                << source << ", each cue subset on every log (" << st.pairs << " pairs). "
                << (o.model.empty() ? "No classifier model reached this stage, so the subsets with H are not run.\n\n"
                                    : "HOG cue: the model " + o.model + ".\n\n")
                << "Table 1 measure: among frames with something other than the target in view, the share whose "
                   "highest-valued point lies within 0.3 m of the true target (paper, Table 1: 95.5 / 84.6 / 92.3 / "
                   "97.9 % for L / H / C / integrated on the real corridor).\n\n"
                << md << "\n";
  }
}

DemoStageRegistrar reg{30, "track", run_stage};

}  // namespace
}  // namespace tagalong
