#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>

#include <doctest/doctest.h>

#include "vision/box_scorer.hpp"

using namespace tagalong;

namespace {

// 200 learners on random dimensions, 16 bins over [0, 0.32) with random
// outputs: H reacts to small descriptor changes, which makes the comparison
// with the resize path strict.
std::shared_ptr<BoostedModel> random_model(unsigned seed, int weak = 200) {
  auto m = std::make_shared<BoostedModel>();
  cv::RNG rng(seed);
  m->bins = 16;
  const int dims = m->hog.descriptor_size();
  for (int t = 0; t < weak; ++t) {
    m->feature.push_back(rng.uniform(0, dims));
    m->lo.push_back(0.f);
    m->inv_width.push_back(50.f);
    for (int b = 0; b < m->bins; ++b) m->outputs.push_back(rng.uniform(-1.f, 1.f));
  }
  return m;
}

cv::Mat textured_frame(unsigned seed) {
  cv::Mat img(480, 640, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(img, img, cv::Size(9, 9), 3);
  for (int k = 0; k < 40; ++k)  // edges for the gradients
    cv::rectangle(img, cv::Rect(rng.uniform(0, 600), rng.uniform(0, 440), rng.uniform(10, 120), rng.uniform(20, 200)),
                  cv::Scalar(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255)), cv::FILLED);
  return img;
}

}  // namespace

TEST_CASE("BoxScorer reads only the model's blocks and scores a window exactly as the full descriptor") {
  // A model reading dimensions of two blocks only (block 0 and block 54).
  auto m = random_model(3, 0);
  m->bins = 4;
  for (int d : {0, 5, 35, 54 * 36 + 7}) {
    m->feature.push_back(d);
    m->lo.push_back(0.f);
    m->inv_width.push_back(20.f);
    for (float o : {-1.f, -0.25f, 0.5f, 2.f}) m->outputs.push_back(o);
  }
  BoxScorer two(m);
  CHECK(two.used_blocks() == 2);
  CHECK(two.total_blocks() == 55);

  auto big = random_model(4);
  BoxScorer s(big);
  CHECK(s.used_blocks() > 2);
  cv::Mat grey;
  cv::cvtColor(textured_frame(1), grey, cv::COLOR_BGR2GRAY);
  for (const cv::Rect r : {cv::Rect(0, 0, 18, 36), cv::Rect(100, 50, 18, 36), cv::Rect(300, 200, 18, 36)}) {
    const cv::Mat w = grey(r).clone();
    const std::vector<float> d = hog_descriptor(w, big->hog);
    CHECK(s.score_window(w) == big->score(d.data()));  // bit-identical: same code as HogLevel
    CHECK(two.score_window(w) == m->score(hog_descriptor(w, m->hog).data()));
  }
}

TEST_CASE("BoxScorer scores joint weak learners exactly as the full descriptor") {
  auto m = random_model(6, 0);
  m->kind = WeakKind::joint;
  m->joint_bins = 8;
  cv::RNG rng(11);
  const int dims = m->hog.descriptor_size();
  for (int t = 0; t < 150; ++t) {
    m->feature.push_back(rng.uniform(0, dims));
    m->feature2.push_back(rng.uniform(0, dims));
    m->lo.push_back(0.f);
    m->lo2.push_back(0.f);
    m->inv_width.push_back(50.f);
    m->inv_width2.push_back(50.f);
    for (int c = 0; c < 64; ++c) m->outputs.push_back(rng.uniform(-1.f, 1.f));
  }
  BoxScorer s(m);
  cv::Mat grey;
  cv::cvtColor(textured_frame(3), grey, cv::COLOR_BGR2GRAY);
  for (const cv::Rect r : {cv::Rect(0, 0, 18, 36), cv::Rect(200, 90, 18, 36), cv::Rect(600, 400, 18, 36)}) {
    const cv::Mat w = grey(r).clone();
    const std::vector<float> d = hog_descriptor(w, m->hog);
    CHECK(s.score_window(w) == m->score(d.data()));
    CHECK(m->score(d.data()) != 0.0);
  }
}

TEST_CASE("BoxScorer agrees with the resize path of score_region within one grey level per window pixel") {
  auto m = random_model(5);
  BoxScorer s(m);
  s.keep_windows(true);
  const cv::Mat frame = textured_frame(2);
  cv::Mat grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  cv::RNG rng(7);
  std::vector<cv::Rect> boxes;
  for (int k = 0; k < 150; ++k) {
    const int h = rng.uniform(36, 470), w = std::max(18, int(std::lround(h * 0.5)));
    boxes.emplace_back(rng.uniform(-w / 2, 640 - w / 2), rng.uniform(-h / 3, 480 - h / 2), w, h);
  }
  boxes.emplace_back(0, 0, 36, 72);       // integer scale (OpenCV's fast area path)
  boxes.emplace_back(600, 400, 90, 180);  // leaves the frame right and bottom
  boxes.emplace_back(10, 10, 12, 24);     // smaller than the window: resize path
  const std::vector<double> fast = s.score(frame, boxes);
  REQUIRE(fast.size() == boxes.size());
  int exact = 0, px_diff = 0, px_total = 0;
  double worst_h = 0, sum_h = 0;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const double slow = score_region(*m, grey, boxes[i]);
    const cv::Mat ref = region_to_window(grey, boxes[i], m->hog.window);
    const cv::Mat& w = s.last_windows()[i];
    if (w.empty()) {  // took the resize path itself
      CHECK(boxes[i].height < 36);
      CHECK(fast[i] == slow);
      continue;
    }
    cv::Mat diff;
    cv::absdiff(w, ref, diff);
    double mx = 0;
    cv::minMaxLoc(diff, nullptr, &mx);
    CHECK(mx <= 1.0);  // exact area weights vs OpenCV's float ones: rounding only
    px_diff += cv::countNonZero(diff);
    px_total += int(diff.total());
    // Given the same window the score is the same; given the rounded one it
    // moves only where a learner's value sits on a bin edge.
    CHECK(s.score_window(ref) == slow);
    exact += fast[i] == slow ? 1 : 0;
    worst_h = std::max(worst_h, std::abs(fast[i] - slow));
    sum_h += std::abs(fast[i] - slow);
  }
  MESSAGE("pixels differing by one grey level: " << px_diff << " of " << px_total << "; boxes with identical H: "
                                                 << exact << "; mean |dH| " << sum_h / boxes.size() << ", worst " << worst_h);
  CHECK(px_diff <= px_total / 50);  // under 2 % of the window pixels
  CHECK(exact * 100 >= int(boxes.size() - 1) * 95);  // >= 95 % of the boxes score identically
  CHECK(sum_h / double(boxes.size()) < 0.1);
}
