#pragma once
// The H cue of a frame's points (Eq. 8): each person box widened to the
// classifier's window (hog_box_scale), snapped (hog_snap) so that points of
// one person share boxes, and scored once per distinct box. With hog_shifts
// = k the box is also scored k snap cells to either side and H is the
// largest: the Daimler-trained classifier drops steeply when the person is
// off the window's centre by a few percent of its width (tagalong hog-check),
// while the box of a point can be off by more than that (the point lies on
// a leg, the person's middle is estimated).
#include <optional>
#include <vector>
#include <opencv2/core.hpp>

#include "tracking/region_scorer.hpp"
#include "tracking/tracker_options.hpp"

namespace tagalong::tracking {

// H per person box (NaN where the box is empty).
std::vector<double> hog_cue(RegionScorer& scorer, const cv::Mat& bgr, const std::vector<std::optional<cv::Rect>>& boxes,
                            const TrackerOptions& opt);

}  // namespace tagalong::tracking
