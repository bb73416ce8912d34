#include "tracking/tracker.hpp"

#include <algorithm>
#include <array>
#include <ctime>
#include <map>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "laser/representative_points.hpp"
#include "tracking/hog_cue.hpp"
#include "tracking/person_region.hpp"

namespace tagalong::tracking {

namespace {
// Per-cue times are CPU time of the calling thread: on a machine shared with
// other jobs wall-clock splits of a millisecond are mostly noise.
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
  }
};
double ms_since(double t0) { return Clock::now() - t0; }

}  // namespace

struct Tracker::Images {
  const cv::Mat* bgr = nullptr;  // full size, for H and C
  bool ok = false;
};

Tracker::Tracker(const TrackerOptions& opt, std::optional<CameraModel> camera, std::shared_ptr<RegionScorer> hog)
    : opt_(opt), cam_(std::move(camera)), hog_(std::move(hog)), pf_(opt.pf), rng_(opt.seed) {
  if (opt_.cues.count() == 0) throw InputError("", "tracking.cues", "needs at least one cue");
  if (opt_.cues.has(kH) && !hog_)
    throw InputError("", "tracking.cues", "the H (HOG) cue needs a classifier model (--model)");
}

std::optional<cv::Rect> Tracker::region(const Eigen::Vector2d& p) const {
  if (!cam_) return std::nullopt;
  return person_region(*cam_, p, opt_.region);
}

double Tracker::color_of(const Images& im, const cv::Rect& box) const {
  const vision::HsHistogram h = vision::hs_histogram_sampled(*im.bgr, box, opt_.color_samples);
  return h.empty() ? NAN : vision::bhattacharyya(target_hist_, h);
}

void Tracker::start(const LaserScan& scan, const cv::Mat* bgr, const Eigen::Vector2d& target) {
  if (scan.size() > 0 && (!matcher_ || matcher_->angle_increment_rad() != std::abs(double(scan.angle_increment_rad))))
    matcher_ = std::make_unique<laser::LegTemplateMatcher>(opt_.laser, scan.angle_increment_rad,
                                                           std::max(1.0, double(scan.range_max_m)));
  target_hist_ = {};
  if (bgr && !bgr->empty() && cam_)
    if (const auto r = region(target)) target_hist_ = vision::hs_histogram_sampled(*bgr, *r, 0);  // every pixel
  pf_.init(target, rng_);
  lost_ = false;
  misses_ = 0;
}

void Tracker::evaluate(const LaserScan& scan, const Images& im, std::vector<PointRecord>& pts, CueTimes& t) const {
  if (opt_.cues.has(kL)) {
    const auto t0 = Clock::now();
    for (auto& p : pts) {
      laser::RepresentativePoint rp;
      rp.beam = p.beam;
      rp.range_m = (scan.mount.inverse() * p.xy_m).norm();
      p.L = matcher_->score(scan, rp).L;
    }
    t.L_ms += ms_since(t0);
  }
  // H and C per distinct snapped box (neighbouring points of one person give
  // nearly the same box).
  const bool want_h = opt_.cues.has(kH) && im.ok, want_c = opt_.cues.has(kC) && im.ok && has_color_model();
  if (!want_h && !want_c) return;
  // Each point's region is that of the person it belongs to, centred between
  // the legs (region_centre_radius_m), not on the leg the point lies on.
  std::vector<Eigen::Vector2d> xy(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) xy[i] = pts[i].xy_m;
  const auto centre = local_centroids(xy, opt_.region_centre_radius_m);
  std::vector<std::optional<cv::Rect>> regions(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) regions[i] = region(centre[i]);
  if (want_h) {
    const auto t0 = Clock::now();
    const std::vector<double> h = hog_cue(*hog_, *im.bgr, regions, opt_);
    // How much of the whole person's HOG window the image shows: a person
    // near the robot is cut by the frame (head out of view) and the
    // classifier, trained on whole pedestrians, reads the cut person as
    // none; below hog_min_visible H carries no evidence there.
    const cv::Size size = im.bgr->size();
    const double aspect = hog_->window_aspect();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!regions[i]) continue;
      const auto full = person_box(*cam_, centre[i], opt_.region);
      pts[i].H_visible =
          full ? visible_share(hog_window(*full, opt_.hog_box_scale, aspect, opt_.hog_box_raise), size) : 0.0;
      pts[i].H = pts[i].H_visible >= opt_.hog_min_visible ? h[i] : NAN;
    }
    t.H_ms += ms_since(t0);
  }
  if (want_c) {
    const auto t0 = Clock::now();
    std::map<std::array<int, 4>, double> cache;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (const auto& r = regions[i]) {
        const cv::Rect b = snap_box(*r, opt_.hog_snap, double(r->width) / double(r->height));
        const std::array<int, 4> key{b.x, b.y, b.width, b.height};
        auto it = cache.find(key);
        if (it == cache.end()) it = cache.emplace(key, color_of(im, b)).first;
        pts[i].C = it->second;
      }
    t.C_ms += ms_since(t0);
  }
}

FrameResult Tracker::step(const LaserScan& scan, const cv::Mat* bgr, const Pose2* ego, double dt_s, bool keep_all) {
  if (!pf_.initialised()) throw RuntimeError("tracker: step() before start()");
  FrameResult out;
  if (scan.size() == 0 || scan.valid.size() != scan.size()) {
    out.estimate_m = pf_.particles().empty() ? Eigen::Vector2d(0, 0) : pf_.estimate(0);
    out.lost = lost_;
    return out;
  }
  if (!matcher_ || matcher_->angle_increment_rad() != std::abs(double(scan.angle_increment_rad)))
    matcher_ = std::make_unique<laser::LegTemplateMatcher>(opt_.laser, scan.angle_increment_rad,
                                                           std::max(1.0, double(scan.range_max_m)));
  auto t0 = Clock::now();
  if (ego) pf_.apply_ego_motion(*ego);
  pf_.predict(dt_s, rng_);
  out.times.filter_ms += ms_since(t0);

  t0 = Clock::now();
  const auto reps = laser::representative_points(scan, opt_.laser);
  Eigen::Vector2d centre(0, 0);
  for (const auto& x : pf_.particles()) centre += x;
  centre /= double(pf_.particles().size());
  const bool all = keep_all || lost_ || opt_.eval_scope == "all";
  const double r2 = opt_.eval_radius_m * opt_.eval_radius_m;
  out.points.reserve(reps.size());
  for (const auto& rp : reps) {
    PointRecord p;
    p.beam = rp.beam;
    p.angle_rad = rp.angle_rad;
    p.xy_m = scan.mount * rp.xy_m;
    if (all || (p.xy_m - centre).squaredNorm() <= r2) out.points.push_back(p);
  }
  out.times.points_ms = ms_since(t0);

  Images im;
  if (bgr && !bgr->empty() && cam_) {
    if (bgr->type() != CV_8UC3) throw InputError("", "image", "the tracker expects 8-bit BGR frames");
    im.bgr = bgr;
    im.ok = true;
  }
  evaluate(scan, im, out.points, out.times);

  t0 = Clock::now();
  std::vector<Eigen::Vector2d> xy(out.points.size());
  std::vector<std::array<double, 3>> raw(out.points.size());
  for (std::size_t i = 0; i < out.points.size(); ++i) {
    xy[i] = out.points[i].xy_m;
    raw[i] = {out.points[i].L, out.points[i].H, out.points[i].C};
  }
  // H where the image shows too little of the person is no evidence (not the
  // lowest value, as outside the camera).
  std::vector<std::array<bool, 3>> no_evidence;
  if (opt_.hog_min_visible > 0) {
    no_evidence.assign(out.points.size(), {false, false, false});
    for (std::size_t i = 0; i < out.points.size(); ++i)
      no_evidence[i][kH] = out.points[i].H_visible < opt_.hog_min_visible;  // false for NaN
  }
  out.fusion = fuse(xy, raw, opt_.cues, opt_.d_a_mm / 1000.0, opt_.fusion_axis, opt_.fusion_stats,
                    opt_.fusion_scale, no_evidence);
  for (std::size_t i = 0; i < out.points.size(); ++i) {
    auto& p = out.points[i];
    p.VL = out.fusion.VL[i];
    p.VH = out.fusion.VH[i];
    p.VC = out.fusion.VC[i];
    p.V = out.fusion.V[i];
    if (out.best_point < 0 || p.V > out.points[std::size_t(out.best_point)].V) out.best_point = int(i);
  }
  out.times.fusion_ms = ms_since(t0);

  t0 = Clock::now();
  if (lost_) {
    // Re-acquire: with the colour model when the colour cue is in use, else
    // the highest-valued point of the whole scan.
    int pick = -1;
    if (opt_.cues.has(kC) && has_color_model()) {
      double best = opt_.reacquire_min_c;
      for (std::size_t i = 0; i < out.points.size(); ++i)
        if (std::isfinite(out.points[i].C) && out.points[i].C >= best) {
          best = out.points[i].C;
          pick = int(i);
        }
    } else {
      pick = out.best_point;
    }
    if (pick >= 0) {
      pf_.init(out.points[std::size_t(pick)].xy_m, rng_);
      lost_ = false;
      misses_ = 0;
      ++recoveries_;
      out.reacquired = true;
    }
  }
  out.support = pf_.weight(xy, out.fusion.V);
  if (!out.reacquired) {
    misses_ = out.support < opt_.lost_support_min ? misses_ + 1 : 0;
    if (!lost_ && misses_ >= opt_.lost_frames) {
      lost_ = true;
      out.lost_now = true;
      ++losses_;
    }
  }
  out.estimate_m = pf_.estimate(dt_s);
  pf_.resample(rng_);
  out.lost = lost_;
  out.times.filter_ms += ms_since(t0);
  return out;
}

}  // namespace tagalong::tracking
