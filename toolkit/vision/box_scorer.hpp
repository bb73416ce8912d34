#pragma once
// Scores many person boxes of one frame with the boosted HOG classifier: the
// resize path of score_region(model, frame, box) (box resized to the window
// by area averaging, HOG, Eq. 8), made cheap for the tracker:
//  - the frame is converted to grey and integrated once per call, only over
//    the union of the boxes (edges replicated where a box leaves the frame,
//    as region_to_window does);
//  - each box is area-averaged straight to the window from that integral
//    image. The weights are exact (the integral of a piecewise-constant image
//    is bilinear inside each pixel); OpenCV's INTER_AREA computes the same
//    weights in float, so a window pixel can differ by one grey level where
//    the average lies within rounding of .5;
//  - only the HOG blocks that the model's weak learners read are computed
//    (list built at construction), into reused buffers, with the same code as
//    HogLevel (vision/hog_detail.hpp), so a given window scores bit-identically
//    to model.score(hog_descriptor(window)).
// Boxes smaller than the window (upsampling) take the resize path.
// Not thread-safe (scratch buffers): one scorer per tracker.
#include <memory>
#include <vector>
#include <opencv2/core.hpp>

#include "vision/boosted_classifier.hpp"
#include "vision/hog_detail.hpp"

namespace tagalong {

class BoxScorer {
 public:
  explicit BoxScorer(std::shared_ptr<const BoostedModel> model);

  // H of each box of `frame` (8-bit BGR or grey). Boxes may leave the frame.
  std::vector<double> score(const cv::Mat& frame, const std::vector<cv::Rect>& boxes);
  // With keep_windows(true), last_windows() holds the window-sized grey
  // image each box was averaged to by the last score() call (empty for boxes
  // that took the resize path); for tests.
  void keep_windows(bool on) { keep_windows_ = on; }
  const std::vector<cv::Mat>& last_windows() const { return windows_; }
  // H of one window-sized 8-bit grey image, computing only the used blocks.
  double score_window(const cv::Mat& window8u);

  int used_blocks() const { return int(block_xy_.size()); }
  int total_blocks() const { return model_->hog.blocks_per_window().area(); }
  const BoostedModel& model() const { return *model_; }

 private:
  std::shared_ptr<const BoostedModel> model_;
  std::vector<hog_detail::PixelVote> votes_;
  std::vector<cv::Point> block_xy_;      // top-left pixel of each used block in the window
  std::vector<std::size_t> learner_ofs_; // per weak learner: offset into blocks_
  std::vector<std::size_t> learner_ofs2_;// joint learners: offset of the second dimension
  std::vector<float> blocks_;            // used blocks x block_hist_size
  hog_detail::OrientationVotes ov_;
  cv::Mat grey_, padded_, integral_, window_;
  std::vector<cv::Mat> windows_;
  bool keep_windows_ = false;
};

}  // namespace tagalong
