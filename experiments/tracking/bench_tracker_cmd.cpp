// `tagalong bench-tracker`: the tracker's figures, each beside its baseline
// in the same run: (1) time of one full three-cue frame (361 beams, 640x480,
// 300 particles) on one core with the split between cues; (2) ablation
// speed-up on 2 threads over 1; (3) integrated value vs single cues on the
// Table 1 measure on scenes with distractors.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <sys/resource.h>

#include "core/command.hpp"
#include "core/error.hpp"
#include "experiments/tracking/ablation.hpp"
#include "experiments/tracking/synthetic_scene.hpp"
#include "experiments/tracking/track_run.hpp"
#include "io/log_hdf5.hpp"

namespace tagalong {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct BenchCmd {
  std::string model, suite, out = "bench-tracker-out";
  int frames = 100, logs = 100, scans = 20, repeats = 2;
  bool json = false, skip_ablation = false;
};

synth::SceneOptions scene(std::uint64_t seed, int scans, int variant) {
  synth::SceneOptions s;
  s.scans = scans;
  s.seed = seed;
  synth::Person t;
  t.start_m = {1.8, -0.2 + 0.05 * double(seed % 5)};
  t.vel_mps = {0.4, 0.02 * double(int(seed % 3) - 1)};
  synth::Person a;
  a.id = 1;
  a.start_m = {2.5, 0.9};
  a.vel_mps = {0.35, -0.05};
  a.shirt_bgr = {200, 140, 30};
  synth::Person b;
  b.id = 2;
  b.start_m = {3.5, -1.0};
  b.vel_mps = {0.1, 0.15};
  b.shirt_bgr = {40, 160, 40};
  if (variant == 1) {  // look-alike: same shirt colour, walking alongside
    a.shirt_bgr = t.shirt_bgr;
    a.start_m = {2.0, 0.6};
    a.vel_mps = t.vel_mps;
  }
  s.people = {t, a, b};
  return s;
}

// Mean per-frame CPU times of the tracker on one core, and wall clock per
// frame (which also counts copying each frame out of the log).
tracking::CueTimes time_frames(const Log& log, track::RunOptions opt, double& wall_ms) {
  const auto t0 = std::chrono::steady_clock::now();
  const track::RunMetrics m = track::run_log(log, opt);
  wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
            double(std::max<std::size_t>(1, m.frames));
  return m.mean_times;
}

json times_json(const std::string& name, const tracking::CueTimes& t) {
  return {{"name", name}, {"total_ms", t.total_ms()}, {"points_ms", t.points_ms}, {"L_ms", t.L_ms}, {"H_ms", t.H_ms},
          {"C_ms", t.C_ms}, {"fusion_ms", t.fusion_ms}, {"filter_ms", t.filter_ms}};
}

// CPU seconds (user + sys) of every waited-for child process so far.
double children_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  auto s = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return s(u.ru_utime) + s(u.ru_stime);
}

// One word for /bin/sh, whatever the path holds.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

int run_bench(const BenchCmd& c) {
  fs::create_directories(c.out);
  const int cv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  json j;
  track::RunOptions base = track::load_run_options("", c.model);
  const bool hog = base.model != nullptr;
  std::cout << "bench-tracker (machine shared with other builds; times are wall clock)\n\n";

  // (1) One frame: 361 beams, 640x480, 300 particles, three people.
  {
    const Log log = synth::make_log(scene(7, c.frames + 1, 0));
    std::vector<std::pair<std::string, track::RunOptions>> runs;
    track::RunOptions near = base;  // the paper's: V only near the particles
    runs.push_back({"configured (near particles, fast HOG, colour sampled)", near});
    track::RunOptions all = base;
    all.tracker.eval_scope = "all";
    runs.push_back({"baseline: every point", all});
    track::RunOptions slow = base;
    slow.tracker.hog_path = "resize";
    runs.push_back({"baseline: HOG resize path (full descriptor)", slow});
    track::RunOptions full = base;
    full.tracker.color_samples = 0;
    runs.push_back({"baseline: colour on every pixel", full});
    track::RunOptions nosnap = base;
    nosnap.tracker.hog_snap = 0;
    runs.push_back({"baseline: HOG box per point (no snapping)", nosnap});
    track::RunOptions pyr = base;
    pyr.tracker.hog_path = "pyramid";
    runs.push_back({"variant: HOG on a per-frame pyramid", pyr});
    std::cout << "(1) one frame, " << log.scans[0].size() << " beams, " << log.frames[0].width_px << "x"
              << log.frames[0].height_px << ", " << base.tracker.pf.particles << " particles, cues "
              << base.tracker.cues.name() << (hog ? "" : " (no --model: H not timed)")
              << ", one core; target 1 ms. CPU ms of the tracking thread per frame (wall ms beside, load-dependent)\n"
              << "| run | total CPU ms | wall ms | points | L | H | C | fusion | filter |\n|---|---|---|---|---|---|---|---|---|\n";
    j["frame"] = json::array();
    // One untimed pass first: OpenCV's and the allocator's first-use set-up
    // (hundreds of ms, once per process) would otherwise land on the first row.
    {
      double ignored = 0;
      time_frames(log, runs.front().second, ignored);
    }
    for (const auto& [name, opt] : runs) {
      double wall = 0;
      const auto t = time_frames(log, opt, wall);
      j["frame"].push_back(times_json(name, t));
      j["frame"].back()["wall_ms"] = wall;
      std::printf("| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n", name.c_str(), t.total_ms(), wall, t.points_ms,
                  t.L_ms, t.H_ms, t.C_ms, t.fusion_ms, t.filter_ms);
    }
    std::cout << "(image decoding is not included: the frames are raw BGR here)\n\n";
  }

  // (2) + (3): the ablation over many synthetic logs, 1 and 2 threads.
  ablation::Options o;
  o.logs_dir = c.suite;
  o.model = c.model;
  o = ablation::options_from_config(ablation::default_config(), o);
  if (!hog) o.subsets = {tracking::CueSet::parse("L"), tracking::CueSet::parse("C"), tracking::CueSet::parse("L+C")};
  if (o.logs_dir.empty()) {
    o.logs_dir = (fs::path(c.out) / "logs").string();
    fs::create_directories(o.logs_dir);
    for (int k = 0; k < c.logs; ++k) {
      const std::string f = (fs::path(o.logs_dir) / ("synthetic-" + std::to_string(k) + ".h5")).string();
      if (fs::exists(f)) continue;
      Log log = synth::make_log(scene(std::uint64_t(k + 1), c.scans, k % 4 == 3 ? 1 : 0));
      log.info.attributes["family"] = k % 4 == 3 ? "lookalike" : "distractors";
      io::write_log_hdf5(log, f);
    }
  }
  if (!c.skip_ablation) {
    // Each timed run is the `tagalong ablate` command itself, in a fresh
    // process, as a user runs it: a second batch inside this process would
    // start with a warm heap (its pages already faulted in), which favours
    // the one-thread run and is not what anyone runs. Repeats alternate 1 and
    // 2 threads and the figure takes each one's fastest run.
    const fs::path exe = fs::read_symlink("/proc/self/exe");
    const std::string cfg = (fs::path(c.out) / "ablation-timing.yaml").string();
    {
      std::ofstream f(cfg);
      if (!o.config.empty()) f << "base: " << fs::absolute(o.config).string() << "\n";
      f << "ablation:\n  subsets: [";
      for (std::size_t k = 0; k < o.subsets.size(); ++k) f << (k ? ", " : "") << o.subsets[k].name();
      f << "]\n";
      if (!f) throw RuntimeError("cannot write " + cfg);
    }
    std::vector<double> secs[2], cpu[2];
    for (int rep = 0; rep < std::max(1, c.repeats); ++rep)
      for (int t = 1; t <= 2; ++t) {
        const std::string out_dir = (fs::path(c.out) / ("ablation-" + std::to_string(t))).string();
        fs::remove_all(out_dir);
        std::string cmd = shell_quote(exe.string()) + " ablate --logs " + shell_quote(o.logs_dir) + " --config " +
                          shell_quote(cfg) + " --out " + shell_quote(out_dir) + " --threads " + std::to_string(t);
        if (hog) cmd += " --model " + shell_quote(c.model);
        cmd += " > " + shell_quote(out_dir + ".log") + " 2>&1";
        const double cpu0 = children_cpu_s();
        const auto t0 = std::chrono::steady_clock::now();
        const int rc = std::system(cmd.c_str());
        secs[t - 1].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        cpu[t - 1].push_back(children_cpu_s() - cpu0);
        if (rc != 0) throw RuntimeError("bench-tracker: the timed ablation failed (see " + out_dir + ".log): " + cmd);
      }
    const double best1 = *std::min_element(secs[0].begin(), secs[0].end());
    const double best2 = *std::min_element(secs[1].begin(), secs[1].end());
    std::cout << "(2) ablation: `tagalong ablate` on " << o.logs_dir << ", " << o.subsets.size() << " subsets, "
              << secs[0].size() << " runs per thread count, alternating, each a fresh process\n"
              << "| threads | wall s, each run | CPU s (user + sys), each run | fastest wall |\n|---|---|---|---|\n";
    for (int t = 0; t < 2; ++t) {
      std::cout << "| " << t + 1 << " |";
      for (double v : secs[t]) std::printf(" %.2f", v);
      std::cout << " |";
      for (double v : cpu[t]) std::printf(" %.2f", v);
      std::printf(" | %.2f |\n", t == 0 ? best1 : best2);
    }
    std::printf("speed-up %.2fx (fastest vs fastest; target >= 1.8x)\n\n", best1 / best2);
    j["ablation"] = {{"seconds_1_thread", best1}, {"seconds_2_threads", best2}, {"speedup", best1 / best2},
                     {"runs_1_thread", secs[0]}, {"runs_2_threads", secs[1]}, {"cpu_s_1_thread", cpu[0]},
                     {"cpu_s_2_threads", cpu[1]}};
  }
  {
    ablation::Options r = o;
    r.out_dir = (fs::path(c.out) / (c.skip_ablation ? "ablation-table" : "ablation-2")).string();
    r.threads = 2;
    ablation::run_batch(r);  // nothing left to do unless the timing runs were skipped
    std::string md;
    const json table = ablation::merge(r, &md);
    j["table1"] = table;
    double integrated = NAN, best_single = -1;
    std::string best_name;
    for (const auto& s : table["subsets"]) {
      const std::string n = s["cues"];
      const double v = s["table1"].is_number() ? s["table1"].get<double>() : NAN;
      if (n == (hog ? "L+H+C" : "L+C")) integrated = v;
      if ((n == "L" || n == "H" || n == "C") && v > best_single) {
        best_single = v;
        best_name = n;
      }
    }
    std::cout << "(3) Table 1 measure on " << r.logs_dir << " (baseline: the best single cue)\n" << md << "\n"
              << "integrated (" << (hog ? "L+H+C" : "L+C, no model") << ") " << integrated << " vs best single cue ("
              << best_name << ") " << best_single << ": " << (integrated > best_single ? "integrated wins" : "integrated does NOT win")
              << "\n";
    j["integrated_beats_single"] = integrated > best_single;
  }
  cv::setNumThreads(cv_threads);
  if (c.json) std::cout << j.dump(2) << "\n";
  return 0;
}

CommandRegistrar reg{"bench-tracker", "Tracker figures beside their baselines: frame time per cue, ablation speed-up, Table 1",
                     [](CLI::App& sub) {
                       auto c = std::make_shared<BenchCmd>();
                       sub.add_option("--model", c->model, "Boosted HOG classifier (without it: no H cue)");
                       sub.add_option("--suite", c->suite, "Folder of simulated logs for (2)-(3) (default: synthetic logs made here)");
                       sub.add_option("--out", c->out, "Working folder")->capture_default_str();
                       sub.add_option("--frames", c->frames, "Frames timed in (1)")->check(CLI::PositiveNumber)->capture_default_str();
                       sub.add_option("--logs", c->logs, "Synthetic logs for (2)-(3)")->check(CLI::PositiveNumber)->capture_default_str();
                       sub.add_option("--scans", c->scans, "Scans per synthetic log")->check(CLI::PositiveNumber)->capture_default_str();
                       sub.add_option("--repeats", c->repeats, "Timed ablation runs per thread count in (2), alternating")
                           ->capture_default_str()
                           ->check(CLI::Range(1, 20));
                       sub.add_flag("--skip-ablation-timing", c->skip_ablation, "Skip (2)");
                       sub.add_flag("--json", c->json, "Also print JSON");
                       return [c] { return run_bench(*c); };
                     }};

}  // namespace
}  // namespace tagalong
