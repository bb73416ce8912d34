// `tagalong track LOG`: the three-cue tracker over one log; per-frame
// estimates, per-point cue values, and the figures of the paper.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/command.hpp"
#include "core/error.hpp"
#include "experiments/tracking/plots.hpp"
#include "experiments/tracking/track_run.hpp"
#include "io/log_reader.hpp"

namespace tagalong {
namespace {

struct TrackCmd {
  std::string log, config, out = "track-out", model;
  std::vector<double> init;
  std::vector<std::size_t> figure_frames;
  int figures = 3;
  bool all_points = false, json = false;
};

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

nlohmann::json metrics_json(const track::RunMetrics& m) {
  auto j = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"frames", m.frames}, {"truth_frames", m.truth_frames}, {"table1", j(m.table1)},
          {"table1_frames", m.table1_frames}, {"mean_error_m", j(m.mean_error_m)}, {"p95_error_m", j(m.p95_error_m)},
          {"within_0_3m", j(m.within)}, {"swaps", m.swaps}, {"losses", m.losses}, {"recoveries", m.recoveries},
          {"ms_per_frame", {{"points", m.mean_times.points_ms}, {"L", m.mean_times.L_ms}, {"H", m.mean_times.H_ms},
                            {"C", m.mean_times.C_ms}, {"fusion", m.mean_times.fusion_ms},
                            {"filter", m.mean_times.filter_ms}, {"total", m.mean_times.total_ms()}}}};
}

int run_track(const TrackCmd& c) {
  namespace fs = std::filesystem;
  track::RunOptions opt = track::load_run_options(c.config, c.model);
  if (c.all_points) opt.tracker.eval_scope = "all";
  if (!c.init.empty()) {
    if (c.init.size() != 2) throw InputError("", "--init", "expects two numbers: x_m y_m");
    opt.init_base_m = Eigen::Vector2d(c.init[0], c.init[1]);
  }
  // Frame by frame: a long log need not fit in memory.
  const std::unique_ptr<LogSource> src = io::open_log(c.log);
  fs::create_directories(c.out);
  std::vector<std::size_t> figs = c.figure_frames;
  const std::size_t n_scans = src->size();
  if (figs.empty() && c.figures > 0 && n_scans > 1)
    for (int k = 1; k <= c.figures; ++k) figs.push_back(std::max<std::size_t>(1, n_scans * k / std::size_t(c.figures + 1)));

  std::ofstream frames(fs::path(c.out) / "frames.csv"), points(fs::path(c.out) / "points.csv");
  if (!frames || !points) throw RuntimeError("cannot write into " + c.out);
  frames << "frame,stamp_s,est_x_m,est_y_m,lost,reacquired,support,points,truth_x_m,truth_y_m,error_m,other_in_view,"
            "best_on_target,swapped\n";
  points << "frame,beam,angle_deg,x_m,y_m,L,H,C,V_L,V_H,V_C,V,H_visible\n";
  std::vector<std::string> written;
  auto cb = [&](const LaserScan& scan, const tracking::FrameResult& fr, const track::FrameRecord& r,
                const tracking::Tracker& tr) {
    const std::size_t i = r.index;
    frames << i << ',' << num(r.stamp_s) << ',' << num(r.estimate_m.x()) << ',' << num(r.estimate_m.y()) << ','
           << int(r.lost) << ',' << int(r.reacquired) << ',' << num(r.support) << ',' << r.points << ','
           << (r.has_truth ? num(r.truth_m.x()) : "") << ',' << (r.has_truth ? num(r.truth_m.y()) : "") << ','
           << num(r.error_m) << ',' << int(r.other_in_view) << ',' << int(r.best_on_target) << ',' << int(r.swapped) << '\n';
    for (const auto& p : fr.points)
      points << i << ',' << p.beam << ',' << num(-p.angle_rad * 180 / M_PI) << ',' << num(p.xy_m.x()) << ','
             << num(p.xy_m.y()) << ',' << num(p.L) << ',' << num(p.H) << ',' << num(p.C) << ',' << num(p.VL) << ','
             << num(p.VH) << ',' << num(p.VC) << ',' << num(p.V) << ',' << num(p.H_visible) << '\n';
    if (std::find(figs.begin(), figs.end(), i) == figs.end()) return;
    std::optional<double> tdeg;
    std::optional<Eigen::Vector2d> truth;
    if (r.has_truth) {
      truth = r.truth_m;
      const Eigen::Vector2d s = scan.mount.inverse() * r.truth_m;
      tdeg = -std::atan2(s.y(), s.x()) * 180 / M_PI;
    }
    const std::string a = (fs::path(c.out) / ("values_" + std::to_string(i) + ".png")).string();
    const std::string b = (fs::path(c.out) / ("particles_" + std::to_string(i) + ".png")).string();
    if (!cv::imwrite(a, track::plot_values(fr, opt.tracker.cues, tdeg)) ||
        !cv::imwrite(b, track::plot_particles(scan, tr.filter().particles(), r.estimate_m, truth)))
      throw RuntimeError("cannot write figures into " + c.out);
    written.push_back(a);
    written.push_back(b);
  };
  const track::RunMetrics m = track::run_source(*src, opt, nullptr, cb);
  nlohmann::json j = metrics_json(m);
  j["log"] = c.log;
  j["cues"] = opt.tracker.cues.name();
  j["figures"] = written;
  std::ofstream(fs::path(c.out) / "summary.json") << j.dump(2) << "\n";
  if (c.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "tracked " << m.frames << " frames with " << opt.tracker.cues.name() << ": mean error "
              << num(m.mean_error_m) << " m, within 0.3 m " << num(m.within) << ", Table 1 measure " << num(m.table1)
              << " (" << m.table1_frames << " frames with others in view), swaps " << m.swaps << ", losses "
              << m.losses << ", recoveries " << m.recoveries << "; " << num(m.mean_times.total_ms())
              << " ms/frame\nwrote " << c.out << "/frames.csv, points.csv, summary.json and " << written.size()
              << " figures\n";
  }
  return 0;
}

CommandRegistrar reg{"track", "Run the three-cue person tracker over a log (CSV per frame and point, figures)",
                     [](CLI::App& sub) {
                       auto c = std::make_shared<TrackCmd>();
                       sub.add_option("log", c->log, "Log (HDF5 from tagalong simulate / convert, or any format tagalong reads)")->required();
                       sub.add_option("--config", c->config, "YAML config (default: the paper's parameters)");
                       sub.add_option("--out", c->out, "Output folder")->capture_default_str();
                       sub.add_option("--model", c->model,
                                      "Boosted HOG classifier (tagalong train); without it the H cue is unavailable");
                       sub.add_option("--init", c->init, "Target position x_m y_m at the first scan (base frame), "
                                                          "when the log has no truth")->expected(2);
                       sub.add_option("--figure-frames", c->figure_frames, "Scans to draw (default: --figures evenly spaced)");
                       sub.add_option("--figures", c->figures, "How many frames to draw")->capture_default_str();
                       sub.add_flag("--all-points", c->all_points, "Evaluate every representative point (eval_scope: all)");
                       sub.add_flag("--json", c->json, "Print the summary as JSON");
                       return [c] { return run_track(*c); };
                     }};

}  // namespace
}  // namespace tagalong
