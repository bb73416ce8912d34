#pragma once
// A suite draws many varied logs from a few scenario families: speeds,
// clothing colours, extra pedestrians, sensor noise and lighting vary per log
// within the ranges the suite file gives. Log i depends only on the suite seed
// and i, so the files are the same whatever the thread count.
#include <cstdint>
#include <string>
#include <vector>

#include "experiments/sim/scenario.hpp"

namespace tagalong::sim {

struct Range {
  double lo = 0, hi = 0;
};

struct SuiteSpec {
  std::string file;
  std::uint64_t seed = 1;
  std::vector<std::string> scenario_files;  // resolved paths
  std::vector<double> weights;
  Range target_speed_scale{0.85, 1.15};
  Range pedestrian_speed_scale{0.8, 1.25};
  int extra_pedestrians_max = 1;
  bool recolour = true;  // draw the target's clothes per log (look-alikes and same-colour objects follow)
  Range laser_noise_sigma_m{0.005, 0.02};
  Range odometry_slip_sigma{0.01, 0.04};
  Range lighting_variation{0.1, 0.4};
  double duration_scale = 1.0;  // shortens every log (the quick demo)
};

SuiteSpec load_suite(const std::string& file);

// Scenario of log i (varied) and the seed to simulate it with.
struct SuiteItem {
  Scenario scenario;
  std::uint64_t seed = 0;
  std::string file_name;  // e.g. "007-lookalike.h5"
};
SuiteItem suite_item(const SuiteSpec& suite, const std::vector<Scenario>& families, std::size_t index);

// Simulates `count` logs into out_dir with `threads` OpenMP threads; returns the paths.
std::vector<std::string> simulate_suite(const SuiteSpec& suite, std::size_t count, const std::string& out_dir,
                                        int threads, const std::string& data_dir, bool camera = true);

}  // namespace tagalong::sim
