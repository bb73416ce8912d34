#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <doctest/doctest.h>

#include "core/error.hpp"
#include "vision/hog.hpp"
#include "test_support.hpp"

using namespace tagalong;

namespace {

cv::HOGDescriptor opencv_hog(const HogParams& p) {
  return cv::HOGDescriptor(p.window, p.block, p.block_stride, p.cell, p.bins, 1, p.win_sigma,
                           cv::HOGDescriptor::L2Hys, p.l2hys_clip, p.gamma_correction,
                           cv::HOGDescriptor::DEFAULT_NLEVELS, p.signed_gradient);
}

// A grey test picture with edges in all orientations and noise.
cv::Mat test_image(cv::Size size, unsigned seed) {
  cv::Mat img(size, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 60, 120);
  for (int k = 0; k < 6; ++k) {
    cv::ellipse(img, cv::Point(rng.uniform(0, size.width), rng.uniform(0, size.height)),
                cv::Size(rng.uniform(2, size.width / 2 + 3), rng.uniform(2, size.height / 2 + 3)),
                rng.uniform(0, 180), 0, 360, cv::Scalar(rng.uniform(0, 255)), -1);
    cv::line(img, cv::Point(rng.uniform(0, size.width), rng.uniform(0, size.height)),
             cv::Point(rng.uniform(0, size.width), rng.uniform(0, size.height)), cv::Scalar(rng.uniform(0, 255)), 1);
  }
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.6);
  return img;
}

// Largest absolute difference and the share of elements above `tol`.
struct Diff {
  double max_abs = 0;
  double share_above = 0;
};
Diff compare(const std::vector<float>& a, const std::vector<float>& b, double tol) {
  REQUIRE(a.size() == b.size());
  Diff d;
  std::size_t above = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = std::abs(double(a[i]) - b[i]);
    d.max_abs = std::max(d.max_abs, e);
    if (e > tol) ++above;
  }
  d.share_above = double(above) / double(a.size());
  return d;
}

}  // namespace

TEST_CASE("HogParams defaults are the Daimler 18x36 layout with 3,960 dimensions") {
  HogParams p;
  CHECK(p.descriptor_size() == 5 * 11 * 4 * 18);
  CHECK(p.descriptor_size() == int(opencv_hog(p).getDescriptorSize()));
  HogParams q = p;
  q.block_stride = {4, 4};
  CHECK_THROWS_AS(q.validate(), InputError);
  q = p;
  q.cell = {4, 4};
  CHECK_THROWS_AS(q.validate(), InputError);
  q = p;
  q.bins = 8;
  CHECK(p.difference(q).find("bins 18 vs 8") != std::string::npos);
}

// Tolerance: our gradients are OpenCV's (same differences, cartToPolar),
// accumulated in a different order; descriptor values (0..clip after
// L2-Hys, ~0.1 typical) agree to 1e-4 absolute.
TEST_CASE("HOG of a window equals cv::HOGDescriptor::compute on the same parameters") {
  std::vector<HogParams> setups(3);
  setups[1].window = {64, 128};
  setups[1].block = {16, 16};
  setups[1].block_stride = {8, 8};
  setups[1].cell = {8, 8};
  setups[2].window = {24, 48};
  setups[2].block = {8, 8};
  setups[2].block_stride = {4, 4};
  setups[2].cell = {4, 4};
  setups[2].bins = 12;
  setups[2].signed_gradient = true;
  setups[2].gamma_correction = true;
  for (std::size_t s = 0; s < setups.size(); ++s) {
    const HogParams& p = setups[s];
    CAPTURE(s);
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const cv::Mat img = test_image(p.window, seed);
      std::vector<float> ref;
      opencv_hog(p).compute(img, ref);
      const std::vector<float> ours = hog_descriptor(img, p);
      const Diff d = compare(ours, ref, 1e-4);
      CHECK(d.max_abs < 1e-4);
      double norm = 0;
      for (float v : ref) norm += v * v;
      CHECK(norm > 1.0);  // a real, non-empty descriptor (each block has unit norm)
    }
  }
}

TEST_CASE("Precomputed HogLevel windows equal cv::HOGDescriptor at the same locations of a larger image") {
  HogParams p;
  const cv::Mat img = test_image({120, 90}, 7);
  HogLevel level(img, p);
  CHECK(level.grid_step() == cv::Size(3, 3));
  const cv::Size n = level.window_positions();
  CHECK(n == cv::Size((120 - 18) / 3 + 1, (90 - 36) / 3 + 1));
  std::vector<cv::Point> locs = {{0, 0}, {3, 0}, {51, 27}, {102, 54}, {30, 9}};
  std::vector<float> ref;
  opencv_hog(p).compute(img, ref, cv::Size(3, 3), cv::Size(0, 0), locs);
  const std::size_t D = std::size_t(p.descriptor_size());
  REQUIRE(ref.size() == locs.size() * D);
  for (std::size_t i = 0; i < locs.size(); ++i) {
    CAPTURE(i);
    const auto ours = level.descriptor(locs[i].x / 3, locs[i].y / 3);
    const std::vector<float> r(ref.begin() + long(i * D), ref.begin() + long((i + 1) * D));
    CHECK(compare(ours, r, 1e-4).max_abs < 1e-4);
    // dimension_offset reads the same values straight from the level.
    const float* base = level.blocks_data() + level.window_base(locs[i].x / 3, locs[i].y / 3);
    for (int d : {0, 35, 72, 400, 1979, int(D) - 1}) CHECK(base[level.dimension_offset(d)] == ours[std::size_t(d)]);
  }
  CHECK_FALSE(level.window_fits(n.width, 0));
  CHECK_THROWS_AS(level.descriptor(n.width, 0), InputError);
}

TEST_CASE("HogImage places regions of any size at the level where they are window-sized") {
  HogParams p;
  const cv::Mat img = test_image({320, 240}, 3);
  HogImage hog(img, p, {36, 240, 1.1});
  REQUIRE(hog.levels().size() > 5);
  CHECK(hog.levels()[0].scale() == doctest::Approx(1.0));
  // A 72 px tall region sits at the level of scale ~0.5, at half its position.
  HogImage::Placement pl;
  REQUIRE(hog.place(cv::Rect(100, 60, 36, 72), pl));
  const HogLevel& L = hog.levels()[std::size_t(pl.level)];
  CHECK(std::abs(std::log(L.scale() / 0.5)) <= std::log(1.1) / 2 + 1e-9);
  const double cx = (100 + 18) * L.scale(), cy = (60 + 36) * L.scale();
  CHECK(std::abs(pl.gx * 3 + 9 - cx) <= 1.5 + 1e-9);
  CHECK(std::abs(pl.gy * 3 + 18 - cy) <= 1.5 + 1e-9);
  // Far larger than the frame: no level holds it.
  CHECK_FALSE(hog.place(cv::Rect(0, 0, 2000, 4000), pl));
}

TEST_CASE("region_to_window replicates edges outside the frame and refuses empty regions") {
  cv::Mat img(40, 40, CV_8UC1, cv::Scalar(0));
  img(cv::Rect(0, 0, 40, 20)) = 200;
  const cv::Mat w = region_to_window(img, cv::Rect(-18, -36, 36, 72), {18, 36});
  CHECK(w.size() == cv::Size(18, 36));
  CHECK(int(w.at<uchar>(0, 0)) == 200);  // replicated top-left corner
  CHECK_THROWS_AS(region_to_window(img, cv::Rect(100, 100, 10, 10), {18, 36}), InputError);
  CHECK_THROWS_AS(region_to_window(img, cv::Rect(0, 0, 0, 10), {18, 36}), InputError);
  CHECK_THROWS_AS(hog_descriptor(img, HogParams{}), InputError);
}

TEST_CASE("configs/paper.yaml's hog section equals the HogParams defaults; bad keys are refused") {
  const auto cfg = ConfigReader::load(std::string(TAGALONG_SOURCE_DIR) + "/configs/paper.yaml");
  CHECK(HogParams::from_yaml(cfg.child("hog")) == HogParams{});
  YAML::Node n = YAML::Load("{windw: [18, 36]}");
  CHECK_THROWS_AS(HogParams::from_yaml(ConfigReader(n, "x.yaml", "hog")), InputError);
  n = YAML::Load("{window: [18]}");
  CHECK_THROWS_AS(HogParams::from_yaml(ConfigReader(n, "x.yaml", "hog")), InputError);
  n = YAML::Load("{block_stride: [4, 4]}");
  CHECK_THROWS_AS(HogParams::from_yaml(ConfigReader(n, "x.yaml", "hog")), InputError);
}
