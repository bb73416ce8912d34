#include "vision/color_histogram.hpp"

#include <algorithm>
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

namespace {
HsHistogram normalised(const cv::Mat& hist) {
  HsHistogram out;
  double total = 0;
  for (int h = 0; h < kHueBins; ++h)
    for (int s = 0; s < kSatBins; ++s) total += hist.at<float>(h, s);
  if (total <= 0) return out;
  for (int h = 0; h < kHueBins; ++h)
    for (int s = 0; s < kSatBins; ++s) out.p[std::size_t(h * kSatBins + s)] = float(hist.at<float>(h, s) / total);
  out.pixels = total;
  return out;
}

cv::Mat calc_hs(const cv::Mat& hsv) {
  const int channels[] = {0, 1};
  const int sizes[] = {kHueBins, kSatBins};
  const float hue_range[] = {0, 180}, sat_range[] = {0, 256};
  const float* ranges[] = {hue_range, sat_range};
  cv::Mat hist;
  cv::calcHist(&hsv, 1, channels, cv::Mat(), hist, 2, sizes, ranges, true, false);
  return hist;
}
}  // namespace

HsHistogram hs_histogram_sampled(const cv::Mat& bgr, const cv::Rect& roi, int max_samples) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw InputError("", "image", "expected an 8-bit 3-channel BGR image");
  const cv::Rect r = roi & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (r.area() <= 0) return {};
  const int step = max_samples > 0 ? std::max(1, int(std::ceil(std::sqrt(double(r.area()) / max_samples)))) : 1;
  cv::Mat picked;
  if (step == 1) {
    picked = bgr(r);
  } else {
    const int ox = std::min(step / 2, r.width - 1), oy = std::min(step / 2, r.height - 1);
    const int nx = (r.width - ox + step - 1) / step, ny = (r.height - oy + step - 1) / step;
    picked.create(ny, nx, CV_8UC3);
    for (int j = 0; j < ny; ++j) {
      const cv::Vec3b* src = bgr.ptr<cv::Vec3b>(r.y + oy + j * step) + r.x + ox;
      cv::Vec3b* dst = picked.ptr<cv::Vec3b>(j);
      for (int i = 0; i < nx; ++i) dst[i] = src[i * step];
    }
  }
  cv::Mat hsv;
  cv::cvtColor(picked, hsv, cv::COLOR_BGR2HSV);
  return normalised(calc_hs(hsv));
}

HsHistogram hs_histogram(const cv::Mat& hsv, const cv::Rect& roi) {
  HsHistogram out;
  const cv::Rect r = roi & cv::Rect(0, 0, hsv.cols, hsv.rows);
  if (r.area() <= 0) return out;
  return normalised(calc_hs(hsv(r)));
}

double bhattacharyya(const HsHistogram& a, const HsHistogram& b) {
  if (a.empty() || b.empty()) return 0.0;
  double c = 0;
  for (std::size_t i = 0; i < a.p.size(); ++i) c += std::sqrt(double(a.p[i]) * double(b.p[i]));
  return c;
}

}  // namespace tagalong::vision
