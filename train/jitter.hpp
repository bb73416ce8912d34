#pragma once
// Jittered training crops: copies of the Daimler crops moved, scaled and
// mirrored the way the tracker's boxes miss the person. The tracker scores
// the box of a representative point, which lies on a leg and is snapped to a
// grid, so the person is off the window's centre by a tenth of its width and
// more (tagalong hog-check), while every Daimler positive is centred.
// Each copy draws its geometry from its own seed derive_seed(seed, crop,
// copy), so the copies do not depend on the thread count.
#include <cstdint>
#include <string>
#include <vector>
#include <opencv2/core.hpp>

#include "core/config.hpp"
#include "train/daimler.hpp"

namespace tagalong {

struct JitterOptions {
  int positive_copies = 0;  // jittered copies added per pedestrian (0: off)
  int negative_copies = 0;  // jittered copies added per non-pedestrian (same geometry law)
  double shift_x = 0.15;    // horizontal shift uniform in +-shift_x window widths
  double shift_y = 0.0;     // vertical shift uniform in +-shift_y window heights
  double scale = 0.05;      // scale factor log-uniform in [1/(1+scale), 1+scale] about the centre
  bool mirror = true;       // each copy mirrored left-right with probability 1/2
  int border = cv::BORDER_REPLICATE;  // how the uncovered margin is filled (replicate | reflect)
  std::uint64_t seed = 1;

  bool enabled() const { return positive_copies > 0 || negative_copies > 0; }
  // Section `jitter`: positive_copies, negative_copies, shift_x, shift_y,
  // scale, mirror, border, seed (InputError naming the key on bad values).
  static JitterOptions from_yaml(const ConfigReader& section);
};

// One copy's geometry: the content moves by (dx, dy) pixels and is scaled by
// `scale` about the crop's centre, after an optional left-right mirror.
struct JitterDraw {
  double dx_px = 0, dy_px = 0, scale = 1;
  bool mirrored = false;
};

JitterDraw draw_jitter(const JitterOptions& opt, cv::Size crop, std::uint64_t seed);
// Same size as `crop`; bilinear, the margin filled by opt.border.
cv::Mat apply_jitter(const cv::Mat& crop, const JitterDraw& d, int border);

// `crops` followed by the jittered copies (crop i's copy k named
// files[i] + "#jitter<k>"), OpenMP across crops.
LabelledCrops add_jittered_copies(const LabelledCrops& crops, const JitterOptions& opt, int threads);

}  // namespace tagalong
