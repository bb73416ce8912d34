#include "experiments/tracking/track_run.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "laser/leg_templates.hpp"
#include "laser/representative_points.hpp"

namespace tagalong::track {

cv::Mat decode_frame(const CameraFrame& f, std::size_t index) {
  const std::string field = "camera frame " + std::to_string(index);
  const std::size_t px = std::size_t(std::max(0, f.width_px)) * std::size_t(std::max(0, f.height_px));
  if (f.encoding == "bgr8" || f.encoding == "rgb8" || f.encoding == "mono8") {
    const std::size_t ch = f.encoding == "mono8" ? 1 : 3;
    if (px == 0 || f.data.size() != px * ch) throw InputError("", field, "raw image size does not match width x height");
    cv::Mat m(f.height_px, f.width_px, ch == 1 ? CV_8UC1 : CV_8UC3, const_cast<std::uint8_t*>(f.data.data()));
    cv::Mat out;
    if (f.encoding == "bgr8") out = m.clone();
    else cv::cvtColor(m, out, f.encoding == "rgb8" ? cv::COLOR_RGB2BGR : cv::COLOR_GRAY2BGR);
    return out;
  }
  if (f.data.empty()) throw InputError("", field, "empty image");
  cv::Mat out = cv::imdecode(f.data, cv::IMREAD_COLOR);
  if (out.empty()) throw InputError("", field, "cannot decode " + f.encoding + " image");
  return out;
}

bool target_in_field_of_view(const LaserScan& scan, const PersonState& target) {
  if (scan.size() == 0) return false;
  const Eigen::Vector2d p = scan.mount.inverse() * Eigen::Vector2d(target.x_m, target.y_m);
  const double a = std::atan2(p.y(), p.x());
  const double a0 = scan.angle_rad(0), a1 = scan.angle_rad(scan.size() - 1);
  return a >= std::min(a0, a1) && a <= std::max(a0, a1) && p.norm() <= double(scan.range_max_m);
}

Eigen::Vector2d initial_target(const LaserScan& s, const TruthFrame* truth, const RunOptions& opt,
                               const std::string& source) {
  if (truth && truth->target) return {truth->target->x_m, truth->target->y_m};
  if (opt.init_base_m) return *opt.init_base_m;
  if (s.size() == 0) throw InputError(source, "scan", "log has no scans");
  const auto pts = laser::representative_points(s, opt.tracker.laser);
  const laser::LegTemplateMatcher m(opt.tracker.laser, s.angle_increment_rad, std::max(1.0, double(s.range_max_m)));
  double best = -1e300;
  std::optional<Eigen::Vector2d> pick;
  for (const auto& p : pts) {
    if (p.range_m < 0.5 || p.range_m > 4.0 || std::abs(p.angle_rad) > 35.0 * M_PI / 180.0) continue;
    // Compare across distances by the share of the best possible score.
    const auto sc = m.score(s, p);
    const double rel = sc.A > 0 ? sc.L / (2.0 * sc.A * opt.tracker.laser.t_max_mm) : -1;
    if (rel > best) {
      best = rel;
      pick = s.mount * p.xy_m;
    }
  }
  if (!pick) throw InputError(source, "scan 0", "no person to start on (no truth, no --init, no leg-like point 0.5-4 m ahead)");
  return *pick;
}

Eigen::Vector2d initial_target(const Log& log, const RunOptions& opt) {
  if (log.scans.empty()) throw InputError(log.info.source_path, "scan", "log has no scans");
  return initial_target(log.scans[0], log.truth.empty() ? nullptr : &log.truth[0], opt, log.info.source_path);
}

RunMetrics run_log(const Log& log, const RunOptions& opt, std::vector<FrameRecord>* records, const FrameCallback& cb) {
  if (log.scans.size() < 2) throw InputError(log.info.source_path, "scan", "needs at least two scans");
  const auto src = make_log_source(log);
  return run_source(*src, opt, records, cb);
}

RunMetrics run_source(LogSource& src, const RunOptions& opt, std::vector<FrameRecord>* records, const FrameCallback& cb) {
  const std::string& source = src.info().source_path;
  if (src.size() < 2) throw InputError(source, "scan", "needs at least two scans");
  std::shared_ptr<tracking::RegionScorer> scorer;
  if (opt.tracker.cues.has(tracking::kH)) {
    if (!opt.model) throw InputError("", "tracking.cues", "the H (HOG) cue needs a classifier model (--model)");
    // Pyramid over the box heights of a person 0.8-10 m away (clipped to the frame).
    scorer = std::make_shared<tracking::HogRegionScorer>(opt.model, tracking::parse_hog_path(opt.tracker.hog_path), 40, 480);
  }
  const std::optional<CameraModel> camera = src.camera();
  tracking::Tracker tr(opt.tracker, camera, scorer);

  // The latest camera frame at or before each scan, decoded once.
  std::optional<double> decoded_stamp;
  cv::Mat decoded;
  auto image_for = [&](const LogFrame& f) -> const cv::Mat* {
    if (!camera || !f.image) return nullptr;
    if (decoded_stamp != f.image->stamp_s) {
      decoded = decode_frame(*f.image, f.index);
      decoded_stamp = f.image->stamp_s;
    }
    return &decoded;
  };

  LogFrame prev, cur;
  if (!src.next(prev)) throw InputError(source, "scan", "needs at least two scans");
  tr.start(prev.scan, image_for(prev), initial_target(prev.scan, prev.truth ? &*prev.truth : nullptr, opt, source));
  RunMetrics m;
  std::vector<double> errors;
  int swap_run = 0;  // consecutive swapped frames (with truth in view)
  tracking::CueTimes sum;
  for (; src.next(cur); std::swap(prev, cur)) {
    const std::size_t i = cur.index;
    const LaserScan& s = cur.scan;
    double dt = s.stamp_s - prev.scan.stamp_s;
    if (!(dt > 0) || !std::isfinite(dt) || dt > 5.0) dt = 0.1;  // bad stamps: assume 10 Hz
    std::optional<Pose2> ego;
    if (prev.odometry && cur.odometry) ego = prev.odometry->between(*cur.odometry);
    const auto fr = tr.step(s, image_for(cur), ego ? &*ego : nullptr, dt);
    FrameRecord r;
    r.index = i;
    r.stamp_s = s.stamp_s;
    r.estimate_m = fr.estimate_m;
    r.lost = fr.lost;
    r.lost_now = fr.lost_now;
    r.reacquired = fr.reacquired;
    r.support = fr.support;
    r.points = fr.points.size();
    if (cur.truth && cur.truth->target && target_in_field_of_view(s, *cur.truth->target)) {
      const auto& tf = *cur.truth;
      r.has_truth = true;
      r.truth_m = {tf.target->x_m, tf.target->y_m};
      r.error_m = (fr.estimate_m - r.truth_m).norm();
      r.other_in_view = tf.other_in_view;
      if (fr.best_point >= 0)
        r.best_on_target = (fr.points[std::size_t(fr.best_point)].xy_m - r.truth_m).norm() <= opt.match_radius_m;
      for (const auto& o : tf.others) {
        const double d = (fr.estimate_m - Eigen::Vector2d(o.x_m, o.y_m)).norm();
        if (d <= opt.match_radius_m && r.error_m > opt.match_radius_m) r.swapped = true;
      }
      errors.push_back(r.error_m);
      if (r.other_in_view) {
        ++m.table1_frames;
        m.table1_hits += r.best_on_target ? 1 : 0;
      }
      swap_run = r.swapped ? swap_run + 1 : 0;
      if (swap_run == std::max(1, opt.swap_min_frames)) ++m.swaps;
    }
    sum.points_ms += fr.times.points_ms;
    sum.L_ms += fr.times.L_ms;
    sum.H_ms += fr.times.H_ms;
    sum.C_ms += fr.times.C_ms;
    sum.fusion_ms += fr.times.fusion_ms;
    sum.filter_ms += fr.times.filter_ms;
    ++m.frames;
    if (cb) cb(s, fr, r, tr);
    if (records) records->push_back(r);
  }
  m.truth_frames = errors.size();
  m.losses = tr.losses();
  m.recoveries = tr.recoveries();
  if (m.table1_frames > 0) m.table1 = double(m.table1_hits) / double(m.table1_frames);
  if (!errors.empty()) {
    double s = 0, within = 0;
    for (double e : errors) {
      s += e;
      within += e <= opt.match_radius_m ? 1 : 0;
    }
    m.mean_error_m = s / double(errors.size());
    m.within = within / double(errors.size());
    std::vector<double> sorted = errors;
    std::sort(sorted.begin(), sorted.end());
    // Nearest-rank 95th percentile.
    const std::size_t k = std::size_t(std::ceil(0.95 * double(sorted.size()))) - 1;
    m.p95_error_m = sorted[std::min(k, sorted.size() - 1)];
  }
  const double n = double(std::max<std::size_t>(1, m.frames));
  m.mean_times = {sum.points_ms / n, sum.L_ms / n, sum.H_ms / n, sum.C_ms / n, sum.fusion_ms / n, sum.filter_ms / n};
  return m;
}

}  // namespace tagalong::track

#include <iostream>

namespace tagalong::track {

RunOptions load_run_options(const std::string& config_path, const std::string& model_path) {
  RunOptions o;
  const ConfigReader root = config_path.empty() ? ConfigReader::empty() : ConfigReader::load(config_path);
  o.tracker = tracking::TrackerOptions::from_yaml(root);
  const bool explicit_cues = root.child("tracking").has("cues");
  if (!model_path.empty()) {
    o.model = std::make_shared<const BoostedModel>(load_model(model_path));
  } else if (o.tracker.cues.has(tracking::kH)) {
    if (explicit_cues)
      throw InputError(config_path, "tracking.cues",
                       "cue set " + o.tracker.cues.name() + " includes H (HOG), which needs a classifier: give --model");
    o.tracker.cues.on[tracking::kH] = false;
    std::cerr << "note: no --model given, so the H (HOG) cue is unavailable; tracking with "
              << o.tracker.cues.name() << "\n";
  }
  return o;
}

}  // namespace tagalong::track
