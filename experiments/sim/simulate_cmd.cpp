// `tagalong simulate`: one scenario to one HDF5 log, or a suite to N logs.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/command.hpp"
#include "core/error.hpp"
#include "experiments/paths.hpp"
#include "experiments/sim/simulator.hpp"
#include "experiments/sim/suite.hpp"
#include "io/log_hdf5.hpp"

namespace tagalong {
namespace {

struct SimulateOptions {
  std::string scenario, suite, out, data;
  std::uint64_t seed = 0;
  bool seed_given = false;
  std::size_t count = 10;
  int threads = 0;
  bool no_camera = false, json = false;
  std::string frames_dir;
  int frame_step = 10;
};

int run_simulate(const SimulateOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string data = o.data.empty() ? default_data_dir() : o.data;
  nlohmann::json out;
  if (!o.suite.empty()) {
    if (!o.scenario.empty()) throw InputError("", "SCENARIO", "give a scenario or --suite, not both");
    sim::SuiteSpec suite = sim::load_suite(o.suite);
    if (o.seed_given) suite.seed = o.seed;
    if (o.count == 0) throw InputError("", "--count", "must be at least 1");
    const auto paths = sim::simulate_suite(suite, o.count, o.out, o.threads > 0 ? o.threads : default_threads(),
                                           data, !o.no_camera);
    out["logs"] = paths;
    out["seed"] = suite.seed;
  } else {
    if (o.scenario.empty()) throw InputError("", "SCENARIO", "give a scenario file or --suite");
    const sim::Scenario s = sim::load_scenario(o.scenario);
    sim::SimOptions opt;
    opt.data_dir = data;
    opt.camera = !o.no_camera;
    const std::uint64_t seed = o.seed_given ? o.seed : s.seed;
    const Log log = sim::simulate(s, seed, opt);
    if (std::filesystem::path(o.out).has_parent_path())
      std::filesystem::create_directories(std::filesystem::path(o.out).parent_path());
    io::write_log_hdf5(log, o.out);
    if (!o.frames_dir.empty()) {
      // The frames as stored (JPEG), decoded to PNG files to look at.
      std::filesystem::create_directories(o.frames_dir);
      for (std::size_t i = 0; i < log.frames.size(); i += std::size_t(std::max(1, o.frame_step))) {
        char name[32];
        std::snprintf(name, sizeof name, "frame-%05zu.png", i);
        const cv::Mat img = cv::imdecode(log.frames[i].data, cv::IMREAD_COLOR);
        if (!cv::imwrite((std::filesystem::path(o.frames_dir) / name).string(), img))
          throw RuntimeError("cannot write frames to " + o.frames_dir);
      }
    }
    out["log"] = o.out;
    out["family"] = s.family;
    out["seed"] = seed;
    out["scans"] = log.scans.size();
    out["frames"] = log.frames.size();
  }
  out["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.json) std::cout << out.dump(2) << "\n";
  else if (out.contains("log"))
    std::cout << "wrote " << o.out << ": " << out["scans"] << " scans, " << out["frames"] << " frames, family "
              << out["family"].get<std::string>() << "\n";
  else
    std::cout << "wrote " << out["logs"].size() << " logs to " << o.out << "\n";
  return 0;
}

CommandRegistrar reg{"simulate", "Simulate a scenario (or a suite of varied scenarios) into HDF5 logs with ground truth",
                     [](CLI::App& sub) {
                       auto o = std::make_shared<SimulateOptions>();
                       sub.add_option("scenario", o->scenario, "Scenario YAML (configs/scenarios/*.yaml)");
                       sub.add_option("--suite", o->suite, "Suite YAML: draw --count varied logs");
                       sub.add_option("--out", o->out, "Output log (.h5), or folder with --suite")->required();
                       sub.add_option("--count", o->count, "Number of logs with --suite")->check(CLI::PositiveNumber)->capture_default_str();
                       sub.add_option("--threads", o->threads, "Worker threads with --suite (default: all cores)")->check(CLI::NonNegativeNumber);
                       sub.add_option("--data", o->data, "Shared data folder (trajectories, INRIA crops)");
                       sub.add_option_function<std::uint64_t>(
                           "--seed", [o](const std::uint64_t& s) { o->seed = s, o->seed_given = true; },
                           "Seed (default: the scenario's or suite's own)");
                       sub.add_flag("--no-camera", o->no_camera, "Skip rendering camera frames");
                       sub.add_flag("--json", o->json, "Print a JSON summary");
                       sub.add_option("--frames-dir", o->frames_dir, "Also write every --frame-step-th camera frame here (PNG)");
                       sub.add_option("--frame-step", o->frame_step, "Frame step for --frames-dir")->capture_default_str();
                       return [o] { return run_simulate(*o); };
                     }};

}  // namespace
}  // namespace tagalong
