#pragma once
// The Real AdaBoost pedestrian classifier of the paper (section 3.3, Eq. 8):
// H(x) = sum_t h_t(x), with one of two kinds of weak learner per model:
//  - single: h_t reads one HOG dimension split into B equal-width bins over
//    [lo, lo + B / inv_width) (values outside fall in the first or last bin),
//    one confidence output per bin;
//  - joint (Mita et al., "Joint Haar-like features", ICCV 2005): h_t reads two
//    dimensions, each quantised as above and then coarsened to J bins
//    (code * J / B), one output per cell of the J x J joint domain, so a
//    learner can respond to the co-occurrence of two gradient cues.
// Inference and the model file live here because they run on the robot;
// training is in train/.
//
// Typical tracker use, per frame:
//   BoostedModel m = load_model("model.h5", &hog_params);
//   HogImage hog(frame, m.hog, {min_box_h, max_box_h});    // once per frame
//   double H = score_region(m, hog, person_box_px);          // many boxes
#include <cstdint>
#include <map>
#include <string>
#include <vector>
#include <opencv2/core.hpp>

#include "vision/hog.hpp"

namespace tagalong {

// The quantiser shared by training and inference, so both put a value in
// the same bin.
inline int quantise(float v, float lo, float inv_width, int bins) {
  const float t = (v - lo) * inv_width;
  if (!(t > 0.f)) return 0;  // also NaN
  const int b = int(t);
  return b < bins ? b : bins - 1;
}

// A joint learner's coarse code of a B-bin code: J of the B bins per axis.
// The trainer and inference share it, so their cells agree.
inline int joint_code(int code, int bins, int joint_bins) { return code * joint_bins / bins; }

enum class WeakKind { single, joint };
const char* weak_kind_name(WeakKind k);

struct BoostedModel {
  // 2: weak-learner kind and the joint learners' second dimension (1 had
  // single learners only).
  static constexpr std::int64_t kFormatVersion = 2;

  HogParams hog;
  WeakKind kind = WeakKind::single;
  int bins = 16;                      // B, quantiser bins per dimension (the trainer sets it)
  int joint_bins = 0;                 // J (joint only): bins per dimension of the joint domain, 2..B
  std::vector<std::int32_t> feature;  // per weak learner: (first) HOG dimension
  std::vector<float> lo, inv_width;   // per weak learner: bin edges lo + k / inv_width
  std::vector<std::int32_t> feature2; // joint only: second dimension, and its edges
  std::vector<float> lo2, inv_width2;
  std::vector<float> outputs;         // weak learners x cells(): h = 1/2 ln((W+ + eps)/(W- + eps))

  // Provenance, stored in the file.
  std::string training_digest;        // SHA-like digest of the sorted training file list
  std::int64_t training_samples = 0;
  std::map<std::string, double> metrics;  // e.g. train_error, train_seconds

  int weak_count() const { return int(feature.size()); }
  bool joint() const { return kind == WeakKind::joint; }
  // Outputs per weak learner: B (single) or J * J (joint).
  int cells() const { return joint() ? joint_bins * joint_bins : bins; }
  // Output of single weak learner `t` for a descriptor value.
  float weak_output(int t, float v) const {
    return outputs[std::size_t(t) * bins + quantise(v, lo[t], inv_width[t], bins)];
  }
  // Output of joint weak learner `t` for the values of its two dimensions.
  float weak_output(int t, float v, float v2) const {
    const int a = joint_code(quantise(v, lo[t], inv_width[t], bins), bins, joint_bins);
    const int b = joint_code(quantise(v2, lo2[t], inv_width2[t], bins), bins, joint_bins);
    return outputs[std::size_t(t) * cells() + std::size_t(a * joint_bins + b)];
  }
  // Output of weak learner `t` (either kind) reading descriptor values
  // through `at(dimension)`.
  template <class At>
  float weak_output_at(int t, const At& at) const {
    return joint() ? weak_output(t, at(feature[t]), at(feature2[t])) : weak_output(t, at(feature[t]));
  }
  // H over the first `n_weak` learners (all when < 0) for one descriptor.
  double score(const float* descriptor, int n_weak = -1) const;
  // H of the window at grid position (gx, gy) of a precomputed level.
  double score_window(const HogLevel& level, int gx, int gy) const;
  // H of every window position of a level (row-major, gy outer), for
  // scanning; offsets into the level are computed once.
  std::vector<float> score_all_windows(const HogLevel& level) const;
  // Consistency of the arrays; InputError naming `file` and the field.
  void validate(const std::string& file = "") const;
};

// H of a frame region of any pixel size: read from the pyramid level where
// the region is window-sized (nearest grid position); where no level fits
// (region far outside the pyramid's range) the region is resized to the
// window from the frame instead, so there is always an answer.
double score_region(const BoostedModel& model, const HogImage& hog, const cv::Rect& region_px);
// Resize path only: the region cut from the frame (edges replicated where it
// leaves the frame), resized to the window, described and scored.
double score_region(const BoostedModel& model, const cv::Mat& frame, const cv::Rect& region_px);

// HDF5 model file (io/h5_file.hpp). load_model validates the format name,
// version, array shapes and values, and, when `expected` is given, that the
// HOG parameters equal them; each refusal is an InputError saying what differs.
void save_model(const BoostedModel& model, const std::string& path);
BoostedModel load_model(const std::string& path, const HogParams* expected = nullptr);

}  // namespace tagalong
