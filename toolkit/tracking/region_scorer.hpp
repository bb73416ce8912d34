#pragma once
// What the HOG cue needs from a classifier: a score H for an image region
// (Eq. 8). The boosted HOG classifier of toolkit/vision is plugged in through
// this interface (see tracking/hog_region_scorer.hpp).
#include <opencv2/core.hpp>

namespace tagalong::tracking {

class RegionScorer {
 public:
  virtual ~RegionScorer() = default;
  // gray: the whole frame, CV_8UC1; region: inside it.
  virtual double score(const cv::Mat& gray, const cv::Rect& region) const = 0;
};

}  // namespace tagalong::tracking
