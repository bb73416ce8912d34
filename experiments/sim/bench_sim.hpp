#pragma once
// Figures for `tagalong bench-sim`: the ray caster's scans per second (against
// a naive fixed-step ray marcher as the baseline) and the time to simulate a
// 60 s, 10 Hz log with laser, odometry and camera.
#include <string>

#include "experiments/sim/scenario.hpp"

namespace tagalong::sim {

// A 30 m x 2 m corridor, the target and four pedestrians (the figure's "corridor with 5 people").
Scenario bench_scenario(double duration_s = 60.0);

struct RaycastBench {
  double scans_per_s = 0;        // this caster (grid traversal + analytic circles)
  double naive_scans_per_s = 0;  // baseline: 1/4-cell steps, every circle tested on every beam
  double max_abs_diff_m = 0;     // largest range difference between the two
};
RaycastBench bench_raycast(double seconds);

struct LogBench {
  double seconds = 0, laser_only_seconds = 0;
  std::size_t scans = 0, frames = 0, jpeg_bytes = 0;
  double boxes_ms = 0, render_ms = 0, encode_ms = 0;  // per frame
};
LogBench bench_log(double duration_s);

}  // namespace tagalong::sim
