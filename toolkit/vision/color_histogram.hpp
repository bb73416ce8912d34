#pragma once
// Hue-saturation histograms (paper section 3.4): 16 hue x 8 saturation bins,
// normalised to sum 1, compared by the Bhattacharyya coefficient (Eq. 9).
#include <array>
#include <opencv2/core.hpp>

namespace tagalong::vision {

constexpr int kHueBins = 16;
constexpr int kSatBins = 8;

struct HsHistogram {
  std::array<float, kHueBins * kSatBins> p{};  // p[h * kSatBins + s]; sums to 1 unless empty
  double pixels = 0;                            // how many pixels went in
  bool empty() const { return pixels <= 0; }
};

// BGR (CV_8UC3) -> HSV with OpenCV's 8-bit ranges (H 0..179, S 0..255).
cv::Mat to_hsv(const cv::Mat& bgr);
// Histogram of `roi` of an HSV image (cv::calcHist); an ROI outside the image
// or empty gives an empty histogram.
HsHistogram hs_histogram(const cv::Mat& hsv, const cv::Rect& roi);
// Histogram of `roi` of a BGR image (CV_8UC3) from at most about
// `max_samples` pixels: a regular grid of step ceil(sqrt(area / max_samples))
// in x and y, starting half a step in, so only the sampled pixels are
// converted to HSV. max_samples <= 0: every pixel. Cheap for large person
// boxes; tests bound the change of the Bhattacharyya coefficient against the
// full-pixel histogram.
HsHistogram hs_histogram_sampled(const cv::Mat& bgr, const cv::Rect& roi, int max_samples);
// Eq. 9: sum over bins of sqrt(p * q); 1 for identical, 0 for disjoint
// histograms, 0 when either is empty.
double bhattacharyya(const HsHistogram& a, const HsHistogram& b);

}  // namespace tagalong::vision
