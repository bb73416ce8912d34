#include "vision/color_histogram.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"

namespace tagalong::vision {

cv::Mat to_hsv(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw InputError("", "image", "expected an 8-bit 3-channel BGR image");
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  return hsv;
}

HsHistogram hs_histogram(const cv::Mat& hsv, const cv::Rect& roi) {
  HsHistogram out;
  const cv::Rect r = roi & cv::Rect(0, 0, hsv.cols, hsv.rows);
  if (r.area() <= 0) return out;
  const cv::Mat view = hsv(r);
  const int channels[] = {0, 1};
  const int sizes[] = {kHueBins, kSatBins};
  const float hue_range[] = {0, 180}, sat_range[] = {0, 256};
  const float* ranges[] = {hue_range, sat_range};
  cv::Mat hist;
  cv::calcHist(&view, 1, channels, cv::Mat(), hist, 2, sizes, ranges, true, false);
  double total = 0;
  for (int h = 0; h < kHueBins; ++h)
    for (int s = 0; s < kSatBins; ++s) total += hist.at<float>(h, s);
  if (total <= 0) return out;
  for (int h = 0; h < kHueBins; ++h)
    for (int s = 0; s < kSatBins; ++s) out.p[std::size_t(h * kSatBins + s)] = float(hist.at<float>(h, s) / total);
  out.pixels = total;
  return out;
}

double bhattacharyya(const HsHistogram& a, const HsHistogram& b) {
  if (a.empty() || b.empty()) return 0.0;
  double c = 0;
  for (std::size_t i = 0; i < a.p.size(); ++i) c += std::sqrt(double(a.p[i]) * double(b.p[i]));
  return c;
}

}  // namespace tagalong::vision
