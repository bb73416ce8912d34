#pragma once
// The three-cue person tracker of section 3: representative points, L/H/C at
// each point, PCA fusion, particle filter, lost-target detection and
// re-acquisition by the colour model.
#include <memory>
#include <optional>
#include <vector>
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera_model.hpp"
#include "core/laser_scan.hpp"
#include "core/rng.hpp"
#include "laser/leg_templates.hpp"
#include "tracking/fusion.hpp"
#include "tracking/region_scorer.hpp"
#include "tracking/tracker_options.hpp"
#include "vision/color_histogram.hpp"

namespace tagalong::tracking {

struct PointRecord {
  std::size_t beam = 0;
  double angle_rad = 0;        // view angle, sensor frame (+left)
  Eigen::Vector2d xy_m;        // base frame
  double L = NAN, H = NAN, C = NAN;  // raw cues; NaN = off or unavailable here
  double H_visible = NAN;      // share of the person's HOG window inside the image (NaN: H off or no region)
  double VL = 0, VH = 0, VC = 0, V = 0;
};

// Milliseconds of CPU time of the tracking thread, per part of a frame.
struct CueTimes {
  double points_ms = 0, L_ms = 0, H_ms = 0, C_ms = 0, fusion_ms = 0, filter_ms = 0;
  double total_ms() const { return points_ms + L_ms + H_ms + C_ms + fusion_ms + filter_ms; }
};

struct FrameResult {
  Eigen::Vector2d estimate_m{0, 0};  // base frame
  bool lost = false;
  bool lost_now = false;             // became lost this frame
  bool reacquired = false;           // re-acquired this frame
  double support = 0;
  std::vector<PointRecord> points;   // the evaluated points
  int best_point = -1;               // highest V among `points`
  FusionResult fusion;
  CueTimes times;
};

class Tracker {
 public:
  // `camera`: needed for H and C (without it those cues are unavailable at
  // every point). `hog`: needed when the cue set has H (InputError otherwise).
  Tracker(const TrackerOptions& opt, std::optional<CameraModel> camera, std::shared_ptr<RegionScorer> hog);

  // Before following: the colour model from the target's region in `bgr` (if
  // any) and particles around `target_base_m`.
  void start(const LaserScan& scan, const cv::Mat* bgr, const Eigen::Vector2d& target_base_m);
  // One frame. `ego`: robot motion since the last frame (pose of the new base
  // frame in the old one), if known. `keep_all_points`: evaluate every point
  // whatever eval_scope says (figures).
  FrameResult step(const LaserScan& scan, const cv::Mat* bgr, const Pose2* ego, double dt_s,
                   bool keep_all_points = false);

  const ParticleFilter& filter() const { return pf_; }
  int losses() const { return losses_; }
  int recoveries() const { return recoveries_; }
  bool has_color_model() const { return !target_hist_.empty(); }
  const TrackerOptions& options() const { return opt_; }

 private:
  struct Images;  // per-frame image views
  void evaluate(const LaserScan& scan, const Images& im, std::vector<PointRecord>& pts, CueTimes& t) const;
  double color_of(const Images& im, const cv::Rect& box) const;
  std::optional<cv::Rect> region(const Eigen::Vector2d& p) const;

  TrackerOptions opt_;
  std::optional<CameraModel> cam_;
  std::shared_ptr<RegionScorer> hog_;
  std::unique_ptr<laser::LegTemplateMatcher> matcher_;
  ParticleFilter pf_;
  Rng rng_;
  vision::HsHistogram target_hist_;
  bool lost_ = false;
  int misses_ = 0;
  int losses_ = 0, recoveries_ = 0;
};

}  // namespace tagalong::tracking
