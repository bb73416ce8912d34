#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include <doctest/doctest.h>

#include "core/error.hpp"
#include "io/h5_file.hpp"
#include "vision/boosted_classifier.hpp"
#include "test_support.hpp"

using namespace tagalong;

namespace {

// Three learners with 4 bins over [0, 0.4), outputs chosen by hand.
BoostedModel hand_model() {
  BoostedModel m;
  m.bins = 4;
  m.feature = {0, 100, 1979};
  m.lo = {0.f, 0.f, 0.f};
  m.inv_width = {10.f, 10.f, 10.f};
  m.outputs = {-1, -0.5f, 0.5f, 1,  //
               0.25f, 0, 0, -0.25f,  //
               2, 1, 0, -1};
  m.training_digest = "abc";
  m.training_samples = 7;
  m.metrics = {{"train_error", 0.125}, {"train_seconds", 3.5}};
  return m;
}

// Two joint learners, 4 quantiser bins coarsened to 2: cell (a, b) = (code
// of the first dimension * 2 / 4, code of the second * 2 / 4).
BoostedModel hand_joint_model() {
  BoostedModel m = hand_model();
  m.kind = WeakKind::joint;
  m.joint_bins = 2;
  m.feature = {0, 1979};
  m.lo = {0.f, 0.f};
  m.inv_width = {10.f, 10.f};
  m.feature2 = {7, 0};
  m.lo2 = {0.f, 0.1f};
  m.inv_width2 = {10.f, 20.f};
  m.outputs = {-1, -0.5f, 0.5f, 1,  //
               2, 1, 0, -1};
  return m;
}

cv::Mat noise_image(cv::Size s, unsigned seed) {
  cv::Mat img(s, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(img, img, cv::Size(5, 5), 1.5);
  return img;
}

}  // namespace

TEST_CASE("quantise puts values in equal-width bins and clamps outside values and NaN") {
  CHECK(quantise(0.05f, 0.f, 10.f, 4) == 0);
  CHECK(quantise(0.15f, 0.f, 10.f, 4) == 1);
  CHECK(quantise(0.35f, 0.f, 10.f, 4) == 3);
  CHECK(quantise(7.f, 0.f, 10.f, 4) == 3);
  CHECK(quantise(-1.f, 0.f, 10.f, 4) == 0);
  CHECK(quantise(NAN, 0.f, 10.f, 4) == 0);
}

TEST_CASE("score sums the per-bin outputs of the weak learners (Eq. 8)") {
  const BoostedModel m = hand_model();
  std::vector<float> d(1980, 0.f);
  d[0] = 0.31f;    // bin 3 -> 1
  d[100] = 0.12f;  // bin 1 -> 0
  d[1979] = 0.f;   // bin 0 -> 2
  CHECK(m.score(d.data()) == doctest::Approx(3.0));
  CHECK(m.score(d.data(), 1) == doctest::Approx(1.0));
}

TEST_CASE("joint weak learners read the cell of their two dimensions") {
  const BoostedModel m = hand_joint_model();
  std::vector<float> d(3960, 0.f);
  d[0] = 0.31f;   // learner 0: code 3 -> a = 1
  d[7] = 0.12f;   //            code 1 -> b = 0: cell 2 -> 0.5
  d[1979] = 0.f;  // learner 1: a = 0; second dim 0: (0.31 - 0.1) * 20 = 4.2 -> code 3 -> b = 1: cell 1 -> 1
  CHECK(m.score(d.data()) == doctest::Approx(1.5));
  CHECK(m.score(d.data(), 1) == doctest::Approx(0.5));
  // The precomputed-level paths agree with the descriptor path.
  const cv::Mat img = noise_image({90, 72}, 6);
  HogLevel level(img, m.hog);
  const auto all = m.score_all_windows(level);
  const cv::Size n = level.window_positions();
  for (auto [gx, gy] : std::vector<std::pair<int, int>>{{0, 0}, {4, 2}, {n.width - 1, n.height - 1}}) {
    const auto desc = level.descriptor(gx, gy);
    CHECK(m.score_window(level, gx, gy) == doctest::Approx(m.score(desc.data())));
    CHECK(all[std::size_t(gy * n.width + gx)] == doctest::Approx(m.score(desc.data())));
  }
}

TEST_CASE("score_window on a precomputed level equals score of the computed descriptor") {
  const BoostedModel m = hand_model();
  const cv::Mat img = noise_image({90, 72}, 5);
  HogLevel level(img, m.hog);
  const auto all = m.score_all_windows(level);
  const cv::Size n = level.window_positions();
  REQUIRE(all.size() == std::size_t(n.area()));
  for (auto [gx, gy] : std::vector<std::pair<int, int>>{{0, 0}, {5, 3}, {n.width - 1, n.height - 1}}) {
    const auto d = level.descriptor(gx, gy);
    CHECK(m.score_window(level, gx, gy) == doctest::Approx(m.score(d.data())));
    CHECK(all[std::size_t(gy * n.width + gx)] == doctest::Approx(m.score(d.data())));
  }
  // score_region on a window-sized region at a grid position reads that window.
  HogImage hog(img, m.hog, {36, 72, 1.1});
  CHECK(score_region(m, hog, cv::Rect(9, 6, 18, 36)) == doctest::Approx(m.score_window(level, 3, 2)));
  // The resize path on the same region (window-sized, inside the frame)
  // describes the crop alone, so it is near but not equal; it must be finite.
  CHECK(std::isfinite(score_region(m, img, cv::Rect(9, 6, 18, 36))));
}

TEST_CASE("model save/load round trip keeps every field") {
  test::TempDir dir("model");
  const BoostedModel m = hand_model();
  save_model(m, dir.file("m.h5"));
  const BoostedModel r = load_model(dir.file("m.h5"), &m.hog);
  CHECK(r.hog == m.hog);
  CHECK(r.bins == m.bins);
  CHECK(r.feature == m.feature);
  CHECK(r.lo == m.lo);
  CHECK(r.inv_width == m.inv_width);
  CHECK(r.outputs == m.outputs);
  CHECK(r.training_digest == "abc");
  CHECK(r.training_samples == 7);
  CHECK(r.metrics == m.metrics);
  CHECK(r.kind == WeakKind::single);

  const BoostedModel j = hand_joint_model();
  save_model(j, dir.file("j.h5"));
  const BoostedModel rj = load_model(dir.file("j.h5"), &j.hog);
  CHECK(rj.kind == WeakKind::joint);
  CHECK(rj.joint_bins == 2);
  CHECK(rj.feature == j.feature);
  CHECK(rj.feature2 == j.feature2);
  CHECK(rj.lo2 == j.lo2);
  CHECK(rj.inv_width2 == j.inv_width2);
  CHECK(rj.outputs == j.outputs);
}

TEST_CASE("load_model refuses truncated files, wrong versions, bad arrays and other HOG parameters") {
  test::TempDir dir("model-bad");
  const BoostedModel m = hand_model();
  save_model(m, dir.file("m.h5"));
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  SUBCASE("truncated") {
    const auto size = std::filesystem::file_size(dir.file("m.h5"));
    std::filesystem::copy_file(dir.file("m.h5"), dir.file("t.h5"));
    std::filesystem::resize_file(dir.file("t.h5"), size / 2);
    CHECK(message([&] { load_model(dir.file("t.h5")); }).find("t.h5") != std::string::npos);
  }
  SUBCASE("missing") { CHECK_THROWS_AS(load_model(dir.file("none.h5")), InputError); }
  SUBCASE("wrong version") {
    {
      auto f = h5::File::create(dir.file("v.h5"));
      f.set_attr("/", "format", std::string("tagalong-boosted-hog"));
      f.set_attr("/", "format_version", std::int64_t(99));
    }
    const std::string msg = message([&] { load_model(dir.file("v.h5")); });
    CHECK(msg.find("format_version") != std::string::npos);
    CHECK(msg.find("99") != std::string::npos);
  }
  SUBCASE("not a model") {
    { auto f = h5::File::create(dir.file("o.h5")); f.set_attr("/", "format", std::string("log")); }
    CHECK(message([&] { load_model(dir.file("o.h5")); }).find("format") != std::string::npos);
  }
  SUBCASE("HOG parameters differ from the caller's") {
    HogParams other;
    other.bins = 8;
    other.cell = {6, 6};
    const std::string msg = message([&] { load_model(dir.file("m.h5"), &other); });
    CHECK(msg.find("bins 18 vs 8") != std::string::npos);
    CHECK(msg.find("cell 3x3 vs 6x6") != std::string::npos);
  }
  SUBCASE("inconsistent arrays are refused on save and load") {
    BoostedModel b = hand_model();
    b.feature[1] = 5000;
    CHECK(message([&] { save_model(b, dir.file("b.h5")); }).find("weak/feature") != std::string::npos);
    b = hand_model();
    b.outputs.pop_back();
    CHECK_THROWS_AS(save_model(b, dir.file("b.h5")), InputError);
    b = hand_model();
    b.outputs[0] = INFINITY;
    CHECK_THROWS_AS(save_model(b, dir.file("b.h5")), InputError);
    BoostedModel j = hand_joint_model();
    j.feature2.pop_back();
    CHECK(message([&] { save_model(j, dir.file("b.h5")); }).find("weak/feature2") != std::string::npos);
    j = hand_joint_model();
    j.joint_bins = 3;  // 9 cells per learner, 4 stored
    CHECK(message([&] { save_model(j, dir.file("b.h5")); }).find("weak/outputs") != std::string::npos);
    j = hand_joint_model();
    j.joint_bins = 8;  // more than the quantiser's 4 bins
    CHECK(message([&] { save_model(j, dir.file("b.h5")); }).find("weak/joint_bins") != std::string::npos);
  }
}
