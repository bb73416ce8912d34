#include "tracking/hog_cue.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "tracking/person_region.hpp"

namespace tagalong::tracking {

std::vector<double> hog_cue(RegionScorer& scorer, const cv::Mat& bgr, const std::vector<std::optional<cv::Rect>>& boxes,
                            const TrackerOptions& opt) {
  const double aspect = scorer.window_aspect();
  std::map<std::array<int, 4>, std::size_t> index;
  std::vector<cv::Rect> unique;
  auto add = [&](const cv::Rect& b) {
    const auto [it, fresh] = index.emplace(std::array<int, 4>{b.x, b.y, b.width, b.height}, unique.size());
    if (fresh) unique.push_back(b);
    return it->second;
  };
  const int k = std::max(0, opt.hog_shifts);
  std::vector<std::vector<std::size_t>> which(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    if (!boxes[i]) continue;
    const cv::Rect b = snap_box(hog_window(*boxes[i], opt.hog_box_scale, aspect, opt.hog_box_raise), opt.hog_snap, aspect);
    // Shifts by whole snap cells keep shifted boxes on the grid, so the
    // boxes of neighbouring points still coincide.
    const int g = std::max(1, b.height / (opt.hog_snap > 0 ? opt.hog_snap : 24));
    for (int s = -k; s <= k; ++s) which[i].push_back(add(cv::Rect(b.x + s * g, b.y, b.width, b.height)));
  }
  const std::vector<double> h = scorer.score(bgr, unique);
  std::vector<double> out(boxes.size(), NAN);
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t u : which[i]) out[i] = std::isnan(out[i]) ? h[u] : std::max(out[i], h[u]);
  return out;
}

}  // namespace tagalong::tracking
