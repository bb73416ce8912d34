#include "tracking/region_scorer.hpp"

#include "core/error.hpp"

namespace tagalong::tracking {

HogRegionScorer::HogRegionScorer(std::shared_ptr<const BoostedModel> model, bool pyramid, double min_px, double max_px)
    : model_(std::move(model)), pyramid_(pyramid) {
  if (!model_) throw RuntimeError("HogRegionScorer: no model");
  hog_opt_.min_region_height_px = min_px;
  hog_opt_.max_region_height_px = max_px;
}

double HogRegionScorer::window_aspect() const {
  return double(model_->hog.window.width) / double(model_->hog.window.height);
}

void HogRegionScorer::set_frame(const cv::Mat& gray) {
  gray_ = gray;
  if (pyramid_) hog_ = HogImage(gray, model_->hog, hog_opt_);
}

double HogRegionScorer::score(const cv::Rect& region) const {
  return pyramid_ ? score_region(*model_, hog_, region) : score_region(*model_, gray_, region);
}

}  // namespace tagalong::tracking
