#pragma once
// The tracker over a whole log, with the measures of the ablation: the
// paper's Table 1 measure, position error, swaps, losses and recoveries.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/log.hpp"
#include "tracking/tracker.hpp"
#include "vision/boosted_classifier.hpp"

namespace tagalong::track {

struct RunOptions {
  tracking::TrackerOptions tracker;
  std::shared_ptr<const BoostedModel> model;  // needed when the cues include H
  std::optional<Eigen::Vector2d> init_base_m; // target at the first scan, when the log has no truth
  double match_radius_m = 0.3;                // Table 1 and "within" radius
  // A target swap (the estimate locks onto another person): the estimate is
  // within match_radius of another person and farther than that from the
  // target for this many frames in a row (at 10 Hz, 0.5 s: a crossing
  // pedestrian brushing past the estimate is not a lock; our choice).
  int swap_min_frames = 5;
};

struct FrameRecord {
  std::size_t index = 0;
  double stamp_s = 0;
  Eigen::Vector2d estimate_m{0, 0};
  bool lost = false, lost_now = false, reacquired = false;
  double support = 0;
  bool has_truth = false;       // truth known and the target in the scanner's field of view
  Eigen::Vector2d truth_m{0, 0};
  double error_m = NAN;
  bool other_in_view = false;
  bool best_on_target = false;  // highest-V point within match_radius of the truth
  bool swapped = false;         // estimate within match_radius of another person, not of the target
  std::size_t points = 0;
};

struct RunMetrics {
  std::size_t frames = 0, truth_frames = 0;
  std::size_t table1_frames = 0, table1_hits = 0;
  double table1 = NAN;        // hits / frames with something else in view
  double mean_error_m = NAN, p95_error_m = NAN, within = NAN;
  int swaps = 0, losses = 0, recoveries = 0;
  tracking::CueTimes mean_times;  // per frame
};

// Target at the first scan: the truth if the log has it, else opt.init_base_m,
// else the best leg-template point 0.5-4 m ahead within +-35 deg.
Eigen::Vector2d initial_target(const Log& log, const RunOptions& opt);
Eigen::Vector2d initial_target(const LaserScan& first, const TruthFrame* truth, const RunOptions& opt,
                               const std::string& source = "");
// The image of a frame as BGR (decoding JPEG/PNG, converting rgb8/mono8);
// InputError naming the frame when it cannot be decoded.
cv::Mat decode_frame(const CameraFrame& f, std::size_t index);
// The same into `out`, reusing its buffer when the size and type match.
void decode_frame_into(const CameraFrame& f, std::size_t index, cv::Mat& out);

// Whether the target lies inside the scanner's angular range and maximum
// range (occluded or not). Frames where it does not (e.g. behind the robot
// while it drives home) have no defined tracking answer and are left out of
// every measure.
bool target_in_field_of_view(const LaserScan& scan, const PersonState& target);

// Called after each tracked scan (FrameRecord::index is the scan's index).
using FrameCallback = std::function<void(const LaserScan& scan, const tracking::FrameResult&, const FrameRecord&,
                                         const tracking::Tracker&)>;
// Runs over every scan after the first (the first starts the tracker and
// takes the colour model). Frames match scans by stamp (latest at or before);
// the robot's motion between scans comes from the odometry at each scan.
// run_source walks the log frame by frame (io::open_log streams HDF5 logs,
// so a long log need not fit in memory); run_log runs it on a loaded log.
RunMetrics run_source(LogSource& src, const RunOptions& opt, std::vector<FrameRecord>* records = nullptr,
                      const FrameCallback& cb = {});
RunMetrics run_log(const Log& log, const RunOptions& opt, std::vector<FrameRecord>* records = nullptr,
                   const FrameCallback& cb = {});

// Several runs (the cue subsets of an ablation) stepped together in one pass
// over the source, so that each camera frame is read and decoded once for all
// of them: with one decode per run, PNG decoding was ~45 % of an ablation's
// CPU. Each run's metrics equal run_source's with the same options. A run
// that throws has its error in its slot and the others go on; a source that
// cannot be read throws.
struct RunOutcome {
  std::optional<RunMetrics> metrics;  // empty when the run failed
  std::string error;
};
std::vector<RunOutcome> run_source_together(LogSource& src, const std::vector<RunOptions>& opts);

}  // namespace tagalong::track

namespace tagalong::track {

// Tracker options from a config file ("" = the paper's defaults) and the model
// (if any). Without a model the H cue is dropped with a warning on stderr when
// the cue set is the default one, and refused (InputError) when the config
// names a cue set with H explicitly.
RunOptions load_run_options(const std::string& config_path, const std::string& model_path);

}  // namespace tagalong::track
