#include <cmath>

#include <doctest/doctest.h>
#include <opencv2/imgproc.hpp>

#include "vision/color_histogram.hpp"

using namespace tagalong::vision;

TEST_CASE("Hue-saturation histogram: 16x8 bins, normalised; Bhattacharyya of identical and disjoint ones") {
  cv::Mat img(40, 40, CV_8UC3, cv::Scalar(0, 0, 255));                                  // pure red
  img(cv::Rect(20, 0, 20, 40)).setTo(cv::Scalar(255, 0, 0));                             // right half pure blue
  const cv::Mat hsv = to_hsv(img);
  const HsHistogram red = hs_histogram(hsv, cv::Rect(0, 0, 20, 40));
  const HsHistogram blue = hs_histogram(hsv, cv::Rect(20, 0, 20, 40));
  const HsHistogram both = hs_histogram(hsv, cv::Rect(0, 0, 40, 40));
  CHECK(red.pixels == 800);
  // Red: hue 0 -> bin 0, saturation 255 -> bin 7. Blue: hue 120 (of 180) -> bin 10.
  CHECK(red.p[0 * kSatBins + 7] == doctest::Approx(1.0));
  CHECK(blue.p[10 * kSatBins + 7] == doctest::Approx(1.0));
  double sum = 0;
  for (float v : both.p) sum += v;
  CHECK(sum == doctest::Approx(1.0));
  CHECK(bhattacharyya(red, red) == doctest::Approx(1.0));
  CHECK(bhattacharyya(red, blue) == doctest::Approx(0.0));
  // Half overlap: sqrt(1 * 0.5) = 0.7071.
  CHECK(bhattacharyya(red, both) == doctest::Approx(std::sqrt(0.5)));
  // Empty (outside the image) regions give an empty histogram and 0.
  const HsHistogram none = hs_histogram(hsv, cv::Rect(100, 100, 10, 10));
  CHECK(none.empty());
  CHECK(bhattacharyya(red, none) == 0.0);
}
