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

TEST_CASE("Sampled histograms: every pixel when asked; Bhattacharyya within 0.05 (mean 0.02) of every pixel at 800 samples") {
  cv::Mat img(40, 40, CV_8UC3, cv::Scalar(0, 0, 255));
  img(cv::Rect(20, 0, 20, 40)).setTo(cv::Scalar(255, 0, 0));
  const HsHistogram all = hs_histogram_sampled(img, cv::Rect(0, 0, 40, 40), 0);
  CHECK(all.pixels == 1600);
  CHECK(all.p[0 * kSatBins + 7] == doctest::Approx(0.5));
  const HsHistogram few = hs_histogram_sampled(img, cv::Rect(0, 0, 40, 40), 100);  // step 4: 10 x 10 pixels
  CHECK(few.pixels == 100);
  CHECK(few.p[10 * kSatBins + 7] == doctest::Approx(0.5));
  CHECK(hs_histogram_sampled(img, cv::Rect(50, 50, 5, 5), 100).empty());
  CHECK(hs_histogram_sampled(img, cv::Rect(39, 39, 1, 1), 100).pixels == 1);

  // Person-sized boxes on a noisy scene: a shirt of one colour over a
  // textured background, the model taken from every pixel of one box.
  cv::Mat scene(480, 640, CV_8UC3);
  cv::RNG rng(11);
  rng.fill(scene, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(scene, scene, cv::Size(7, 7), 2);
  for (int k = 0; k < 6; ++k) {
    cv::Mat shirt(200, 60, CV_8UC3, cv::Scalar(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255)));
    cv::Mat noise(shirt.size(), CV_8UC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, 25);
    shirt += noise;
    shirt.copyTo(scene(cv::Rect(20 + k * 100, 150, 60, 200)));
  }
  const HsHistogram model = hs_histogram_sampled(scene, cv::Rect(10, 100, 80, 300), 0);
  const int kSamples = 800;
  double worst = 0, mean = 0;
  for (int k = 0; k < 60; ++k) {
    const int h = rng.uniform(60, 470), w = h * 3 / 10;
    const cv::Rect box(rng.uniform(0, 640 - w), rng.uniform(0, 480 - h / 2), w, h);
    const double full = bhattacharyya(model, hs_histogram_sampled(scene, box, 0));
    const double sampled = bhattacharyya(model, hs_histogram_sampled(scene, box, kSamples));
    worst = std::max(worst, std::abs(full - sampled));
    mean += std::abs(full - sampled) / 60;
  }
  MESSAGE("|C(800 samples) - C(every pixel)|: mean " << mean << ", worst " << worst);
  // The background's hue is random every few pixels (a worst case for
  // sampling: many thinly filled bins, where sqrt(p q) is steep).
  CHECK(mean < 0.02);
  CHECK(worst < 0.05);
}
