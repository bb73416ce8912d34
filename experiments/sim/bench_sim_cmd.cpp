// `tagalong bench-sim`: the simulator's figures beside their targets and a
// naive baseline, measured in one run on one core.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "core/command.hpp"
#include "experiments/sim/bench_sim.hpp"

namespace tagalong {
namespace {

struct BenchSimOptions {
  double seconds = 1.0, duration_s = 60.0;
  bool json = false;
};

int run_bench_sim(const BenchSimOptions& o) {
  omp_set_num_threads(1);  // the figures are per core
  const sim::RaycastBench rc = sim::bench_raycast(o.seconds);
  const sim::LogBench lb = sim::bench_log(o.duration_s);
  if (o.json) {
    nlohmann::json j;
    j["raycast_scans_per_s"] = rc.scans_per_s;
    j["raycast_naive_scans_per_s"] = rc.naive_scans_per_s;
    j["raycast_target_scans_per_s"] = 20000;
    j["raycast_max_abs_diff_m"] = rc.max_abs_diff_m;
    j["log_seconds"] = lb.seconds;
    j["log_laser_only_seconds"] = lb.laser_only_seconds;
    j["log_target_seconds"] = 2.0 * o.duration_s / 60.0;
    j["log_scans"] = lb.scans;
    j["log_frames"] = lb.frames;
    j["log_jpeg_bytes"] = lb.jpeg_bytes;
    j["camera_boxes_ms"] = lb.boxes_ms;
    j["camera_render_ms"] = lb.render_ms;
    j["camera_jpeg_ms"] = lb.encode_ms;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("tagalong bench-sim (CPU time on one core; corridor 30 m x 2 m, 5 people, 361 beams)\n\n");
  std::printf("| figure | this | naive baseline | target |\n|---|---|---|---|\n");
  std::printf("| ray casting, scans/s | %.0f | %.0f | >= 20000 |\n", rc.scans_per_s, rc.naive_scans_per_s);
  std::printf("| %.0f s 10 Hz log, laser+odometry+camera, s | %.2f | - | < %.1f |\n", o.duration_s, lb.seconds,
              2.0 * o.duration_s / 60.0);
  std::printf("| same log without camera, s | %.3f | - | - |\n", lb.laser_only_seconds);
  std::printf("| camera per frame: truth boxes / render / JPEG, ms | %.2f / %.2f / %.2f | - | - |\n", lb.boxes_ms,
              lb.render_ms, lb.encode_ms);
  std::printf("\n%zu scans, %zu JPEG frames (%.1f kB each); largest range difference to the baseline %.4f m\n",
              lb.scans, lb.frames, lb.frames ? lb.jpeg_bytes / 1024.0 / lb.frames : 0.0, rc.max_abs_diff_m);
  return 0;
}

CommandRegistrar reg{"bench-sim", "Time the simulator: ray casting scans/s and a 60 s log with camera",
                     [](CLI::App& sub) {
                       auto o = std::make_shared<BenchSimOptions>();
                       sub.add_option("--seconds", o->seconds, "Time per ray-casting measurement")->capture_default_str();
                       sub.add_option("--duration", o->duration_s, "Length of the timed log (s)")->capture_default_str();
                       sub.add_flag("--json", o->json, "Print JSON");
                       return [o] { return run_bench_sim(*o); };
                     }};

}  // namespace
}  // namespace tagalong
