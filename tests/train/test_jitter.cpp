// Jittered training crops: geometry against hand-computed pixels, the draw
// ranges, determinism across thread counts, the config section, and the
// behaviour it is for (a model trained with shifted positives scores shifted
// test pedestrians higher).
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>
#include <opencv2/core.hpp>

#include <doctest/doctest.h>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "train/classifier_pipeline.hpp"
#include "train/jitter.hpp"
#include "train/synthetic_daimler.hpp"
#include "test_support.hpp"

using namespace tagalong;

namespace {

// Column x holds 10 x (rows all alike).
cv::Mat ramp() {
  cv::Mat m(36, 18, CV_8UC1);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) m.at<std::uint8_t>(y, x) = std::uint8_t(10 * x);
  return m;
}

ConfigReader yaml(const std::string& text) { return ConfigReader(YAML::Load(text), "x.yaml", "jitter"); }

}  // namespace

TEST_CASE("apply_jitter: integer shifts, mirror and scale against hand-computed pixels") {
  const cv::Mat r = ramp();
  // Content moved 3 px right: out(x) = in(x - 3); the margin repeats column 0.
  const cv::Mat right = apply_jitter(r, {3, 0, 1, false}, cv::BORDER_REPLICATE);
  for (int x = 0; x < 18; ++x) CHECK(int(right.at<std::uint8_t>(10, x)) == (x < 3 ? 0 : 10 * (x - 3)));
  // 2 px left, reflected margin: out(x) = in(x + 2); past column 17 it mirrors (18 -> 16, 19 -> 15).
  const cv::Mat left = apply_jitter(r, {-2, 0, 1, false}, cv::BORDER_REFLECT_101);
  for (int x = 0; x < 18; ++x) CHECK(int(left.at<std::uint8_t>(5, x)) == 10 * (x + 2 <= 17 ? x + 2 : 34 - (x + 2)));
  // One row down: out(y) = in(y - 1), rows are alike, row 0 replicated.
  cv::Mat rows(36, 18, CV_8UC1);
  for (int y = 0; y < 36; ++y) rows.row(y).setTo(y * 5);
  const cv::Mat down = apply_jitter(rows, {0, 1, 1, false}, cv::BORDER_REPLICATE);
  CHECK(int(down.at<std::uint8_t>(0, 4)) == 0);
  CHECK(int(down.at<std::uint8_t>(20, 4)) == 95);
  // Mirror without a shift is cv::flip.
  cv::Mat flipped;
  cv::flip(r, flipped, 1);
  CHECK(cv::norm(apply_jitter(r, {0, 0, 1, true}, cv::BORDER_REPLICATE), flipped, cv::NORM_INF) == 0);
  CHECK(cv::norm(r, ramp(), cv::NORM_INF) == 0);  // the input is left as it was
  // Scale 1.25 about the centre (8.5) of a bright bar on columns 6..11 (200 on 50):
  // output column x samples x_s = 8.5 + (x - 8.5) / 1.25. x = 5 -> 5.7 and x = 12 -> 11.3: 0.3 of the
  // way from bright to dark, which cv::warpAffine rounds to 10/32 -> 200 - (10/32) 150 = 153; x = 4 -> 4.9
  // and x = 13 -> 12.1 lie between dark pixels: 50. The bar is 6 + 2 x 0.6875 = 7.4 px wide (6 x 1.25 = 7.5).
  cv::Mat bar(36, 18, CV_8UC1, cv::Scalar(50));
  bar.colRange(6, 12).setTo(200);
  const cv::Mat big = apply_jitter(bar, {0, 0, 1.25, false}, cv::BORDER_REPLICATE);
  CHECK(std::abs(int(big.at<std::uint8_t>(18, 5)) - 153) <= 1);
  CHECK(std::abs(int(big.at<std::uint8_t>(18, 12)) - 153) <= 1);
  CHECK(int(big.at<std::uint8_t>(18, 13)) == 50);
  CHECK(int(big.at<std::uint8_t>(18, 4)) == 50);
  for (int x = 6; x <= 11; ++x) CHECK(int(big.at<std::uint8_t>(18, x)) == 200);
}

TEST_CASE("draw_jitter: every draw within its range, the ranges used, each part switchable") {
  JitterOptions o;
  o.shift_x = 0.15;
  o.shift_y = 0.05;
  o.scale = 0.1;
  const cv::Size s(18, 36);
  double max_dx = 0, max_dy = 0, min_s = 2, max_s = 0;
  int mirrored = 0;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    const JitterDraw d = draw_jitter(o, s, derive_seed(7, k));
    CHECK(std::abs(d.dx_px) <= 0.15 * 18);
    CHECK(std::abs(d.dy_px) <= 0.05 * 36);
    CHECK(d.scale >= 1 / 1.1 - 1e-12);
    CHECK(d.scale <= 1.1 + 1e-12);
    max_dx = std::max(max_dx, std::abs(d.dx_px));
    max_dy = std::max(max_dy, std::abs(d.dy_px));
    min_s = std::min(min_s, d.scale);
    max_s = std::max(max_s, d.scale);
    mirrored += d.mirrored;
  }
  CHECK(max_dx > 0.95 * 0.15 * 18);
  CHECK(max_dy > 0.95 * 0.05 * 36);
  CHECK(min_s < 1 / 1.1 + 0.005);
  CHECK(max_s > 1.1 - 0.005);
  CHECK(mirrored > 900);
  CHECK(mirrored < 1100);
  // Switching the mirror off leaves the other draws as they were.
  JitterOptions no_mirror = o;
  no_mirror.mirror = false;
  const JitterDraw a = draw_jitter(o, s, 99), b = draw_jitter(no_mirror, s, 99);
  CHECK(!b.mirrored);
  CHECK(a.dx_px == b.dx_px);
  CHECK(a.scale == b.scale);
  JitterOptions still;
  still.shift_x = still.shift_y = still.scale = 0;
  still.mirror = false;
  const JitterDraw z = draw_jitter(still, s, 5);
  CHECK(cv::norm(apply_jitter(ramp(), z, cv::BORDER_REPLICATE), ramp(), cv::NORM_INF) == 0);
}

TEST_CASE("add_jittered_copies: counts, names, labels, per-copy seeds, thread-count independence") {
  LabelledCrops in;
  for (int i = 0; i < 5; ++i) {
    in.images.push_back(render_synthetic_pedestrian(std::uint64_t(i + 1), {18, 36}));
    in.labels.push_back(i < 3 ? 1 : -1);
    in.files.push_back("f" + std::to_string(i));
  }
  JitterOptions o;
  o.positive_copies = 2;
  o.negative_copies = 1;
  o.seed = 11;
  const LabelledCrops one = add_jittered_copies(in, o, 1), two = add_jittered_copies(in, o, 2);
  REQUIRE(one.labels.size() == 5 + 3 * 2 + 2 * 1);
  CHECK(one.positives() == 3 + 6);
  CHECK(one.files[5] == "f0#jitter0");
  CHECK(one.files[6] == "f0#jitter1");
  CHECK(one.files[11] == "f3#jitter0");
  CHECK(one.labels[11] == -1);
  for (std::size_t i = 0; i < 5; ++i) CHECK(cv::norm(one.images[i], in.images[i], cv::NORM_INF) == 0);
  // Copy k of crop i comes from seed derive_seed(seed, i, k).
  const cv::Mat expect = apply_jitter(in.images[0], draw_jitter(o, {18, 36}, derive_seed(11, 0, 1)), o.border);
  CHECK(cv::norm(one.images[6], expect, cv::NORM_INF) == 0);
  for (std::size_t i = 0; i < one.images.size(); ++i) CHECK(cv::norm(one.images[i], two.images[i], cv::NORM_INF) == 0);
  o.seed = 12;
  CHECK(cv::norm(add_jittered_copies(in, o, 1).images[5], one.images[5], cv::NORM_INF) > 0);
}

TEST_CASE("jitter config section: configs/paper.yaml equals the defaults, keys, refusals") {
  const JitterOptions d;
  const JitterOptions p =
      JitterOptions::from_yaml(ConfigReader::load(std::string(TAGALONG_SOURCE_DIR) + "/configs/paper.yaml").child("jitter"));
  CHECK(p.positive_copies == d.positive_copies);
  CHECK(p.negative_copies == d.negative_copies);
  CHECK(p.shift_x == d.shift_x);
  CHECK(p.shift_y == d.shift_y);
  CHECK(p.scale == d.scale);
  CHECK(p.mirror == d.mirror);
  CHECK(p.border == d.border);
  CHECK(p.seed == d.seed);
  CHECK(!d.enabled());
  CHECK(JitterOptions::from_yaml(ConfigReader::empty()).border == cv::BORDER_REPLICATE);
  const JitterOptions o = JitterOptions::from_yaml(
      yaml("{positive_copies: 2, negative_copies: 1, shift_x: 0.2, shift_y: 0.01, scale: 0.08, mirror: false, "
           "border: reflect, seed: 9}"));
  CHECK(o.positive_copies == 2);
  CHECK(o.negative_copies == 1);
  CHECK(o.shift_x == 0.2);
  CHECK(o.shift_y == 0.01);
  CHECK(o.scale == 0.08);
  CHECK(!o.mirror);
  CHECK(o.border == cv::BORDER_REFLECT_101);
  CHECK(o.seed == 9);
  CHECK(o.enabled());
  CHECK_THROWS_AS(JitterOptions::from_yaml(yaml("{copies: 1}")), InputError);
  CHECK_THROWS_AS(JitterOptions::from_yaml(yaml("{positive_copies: -1}")), InputError);
  CHECK_THROWS_AS(JitterOptions::from_yaml(yaml("{shift_x: 0.5}")), InputError);
  CHECK_THROWS_AS(JitterOptions::from_yaml(yaml("{scale: -0.1}")), InputError);
  CHECK_THROWS_AS(JitterOptions::from_yaml(yaml("{border: wrap}")), InputError);
}

TEST_CASE("training with shifted positives: more crops, test sets untouched, shifted pedestrians score higher") {
  test::TempDir dir("jitter-train");
  SyntheticDaimlerOptions so;
  so.sets = {"1", "T1"};
  so.positives_per_set = so.negatives_per_set = 200;
  const std::string data = write_synthetic_daimler(dir.file("daimler"), so);
  TrainRequest req;
  req.daimler_dir = data;
  req.sets = {"1"};
  req.test_sets = {"T1"};
  req.boost.weak = 40;
  req.threads = 2;
  req.progress = false;
  const TrainReport plain = run_training(req);
  req.jitter.positive_copies = 2;
  req.jitter.negative_copies = 1;
  req.jitter.shift_x = 0.2;
  const TrainReport jittered = run_training(req);
  CHECK(plain.train_samples == 400);
  CHECK(jittered.train_samples == 400 + 2 * 200 + 200);
  CHECK(jittered.train_positives == 600);
  CHECK(jittered.model.training_digest != plain.model.training_digest);
  CHECK(jittered.methods.front().test.at("T1").n == 400);
  // T1 pedestrians moved by 0.2 of the window width (both ways) against T1
  // non-pedestrians: the model that saw shifted pedestrians separates them better.
  const LabelledCrops t1 = load_daimler(data, {"T1"});
  auto shifted_auc = [&](const BoostedModel& m) {
    std::vector<double> s;
    std::vector<std::int8_t> y;
    for (std::size_t i = 0; i < t1.images.size(); ++i) {
      const double dx = t1.labels[i] > 0 ? (i % 2 ? 3.6 : -3.6) : 0;
      const std::vector<float> d = hog_descriptor(apply_jitter(t1.images[i], {dx, 0, 1, false}, cv::BORDER_REPLICATE), m.hog);
      s.push_back(m.score(d.data()));
      y.push_back(t1.labels[i]);
    }
    return binary_metrics(s, y).auc;
  };
  const double a_plain = shifted_auc(plain.model), a_jit = shifted_auc(jittered.model);
  MESSAGE("AUC on shifted T1 pedestrians: plain " << a_plain << ", jittered " << a_jit);
  CHECK(a_jit > a_plain + 0.02);
}

TEST_CASE("tagalong train reads the jitter section of --config; a bad value exits 2 naming the key") {
  test::TempDir dir("jitter-cli");
  SyntheticDaimlerOptions so;
  so.sets = {"1"};
  so.positives_per_set = so.negatives_per_set = 30;
  const std::string data = write_synthetic_daimler(dir.file("daimler"), so);
  std::ofstream(dir.file("j.yaml")) << "jitter:\n  positive_copies: 2\n  negative_copies: 1\n";
  REQUIRE(test::run_tagalong("train --daimler " + data + " --sets 1 --weak 3 --threads 1 --json --config " +
                                 dir.file("j.yaml") + " --out " + dir.file("m.h5"),
                             dir.file("out.json"), dir.file("err.txt")) == 0);
  const auto j = nlohmann::json::parse(test::read_text(dir.file("out.json")));
  CHECK(j["train_samples"] == 60 + 2 * 30 + 30);
  CHECK(j["train_positives"] == 90);
  std::ofstream(dir.file("bad.yaml")) << "jitter:\n  shift_x: 0.7\n";
  CHECK(test::run_tagalong("train --daimler " + data + " --sets 1 --weak 3 --config " + dir.file("bad.yaml") + " --out " +
                               dir.file("x.h5"),
                           "", dir.file("bad.err")) == 2);
  CHECK(test::read_text(dir.file("bad.err")).find("jitter.shift_x") != std::string::npos);
}
