#pragma once
// What the HOG cue needs from a classifier: a score H for an image region
// (Eq. 8). The boosted HOG classifier of toolkit/vision is plugged in through
// HogRegionScorer; tests may plug in others. One scorer per tracker (it holds
// the current frame).
#include <memory>
#include <opencv2/core.hpp>

#include "vision/boosted_classifier.hpp"

namespace tagalong::tracking {

class RegionScorer {
 public:
  virtual ~RegionScorer() = default;
  // Width / height of the classifier's window: the person box is widened or
  // narrowed to it about its centre before scoring.
  virtual double window_aspect() const = 0;
  // Once per frame, before score(); gray is CV_8UC1.
  virtual void set_frame(const cv::Mat& gray) = 0;
  virtual double score(const cv::Rect& region) const = 0;
};

// The Real AdaBoost HOG classifier (vision/boosted_classifier.hpp). With
// `pyramid` the frame's HOG pyramid is built once per frame (worth it when
// many regions are scored); otherwise each region is cut, resized to the
// window and described (cheaper for the few regions near the particles).
class HogRegionScorer : public RegionScorer {
 public:
  HogRegionScorer(std::shared_ptr<const BoostedModel> model, bool pyramid, double min_region_px = 0,
                  double max_region_px = 0);
  double window_aspect() const override;
  void set_frame(const cv::Mat& gray) override;
  double score(const cv::Rect& region) const override;

 private:
  std::shared_ptr<const BoostedModel> model_;
  bool pyramid_;
  HogImageOptions hog_opt_;
  cv::Mat gray_;
  HogImage hog_;
};

}  // namespace tagalong::tracking
