#include <doctest/doctest.h>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "core/error.hpp"
#include "train/evaluation.hpp"
#include "test_support.hpp"

using namespace tagalong;

TEST_CASE("metrics of a hand-made score list") {
  // Positives 0.9 0.8 0.3 -0.2; negatives 0.5 -0.1 -0.4 -0.6 -0.7 -0.8.
  const std::vector<double> s = {0.9, 0.8, 0.3, -0.2, 0.5, -0.1, -0.4, -0.6, -0.7, -0.8};
  const std::vector<std::int8_t> y = {1, 1, 1, 1, -1, -1, -1, -1, -1, -1};
  const BinaryMetrics m = binary_metrics(s, y);
  CHECK(m.n == 10);
  // Threshold 0: positives right 3, negatives right 5 -> 8/10.
  CHECK(m.accuracy == doctest::Approx(0.8));
  // ROC (fpr, tpr): (0,0) (0,.25) (0,.5) (1/6,.5) (1/6,.75) (2/6,.75) (2/6,1) ...
  // FNR - FPR: at (1/6,.75): .25 - 1/6 = 1/12 > 0; at (2/6,.75): .25 - 1/3 = -1/12.
  // Crossing halfway: FPR = 1/4 = EER.
  CHECK(m.eer == doctest::Approx(0.25));
  CHECK(m.dr_at_fpr_001 == doctest::Approx(0.5));
  CHECK(m.dr_at_fpr_005 == doctest::Approx(0.5));
  // AUC: of the 24 (positive, negative) pairs, 0.9 and 0.8 beat all 6, 0.3 beats 5, -0.2 beats 4.
  CHECK(m.auc == doctest::Approx(21.0 / 24));
  const auto j = m.to_json();
  for (const char* k : {"accuracy", "eer", "auc", "dr_at_fpr_0.01", "dr_at_fpr_0.05", "n"}) CHECK(j.contains(k));
  const auto roc = roc_curve(s, y);
  CHECK(roc.front().fpr == 0);
  CHECK(roc.back().fpr == 1);
  CHECK(roc.back().tpr == 1);
}

TEST_CASE("perfect and inverted scores, ties, and refusals") {
  const std::vector<std::int8_t> y = {1, 1, -1, -1};
  CHECK(binary_metrics({2, 1, -1, -2}, y).eer == doctest::Approx(0));
  CHECK(binary_metrics({-2, -1, 1, 2}, y).eer == doctest::Approx(1));
  // All tied: the ROC jumps from (0,0) to (1,1); EER 0.5.
  CHECK(binary_metrics({0, 0, 0, 0}, y).eer == doctest::Approx(0.5));
  CHECK(binary_metrics({2, 1, -1, -2}, y).auc == doctest::Approx(1));
  CHECK(binary_metrics({-2, -1, 1, 2}, y).auc == doctest::Approx(0));
  // Ties count half: all tied 0.5; one positive tied with one negative, the rest ordered: 3.5 / 4.
  CHECK(binary_metrics({0, 0, 0, 0}, y).auc == doctest::Approx(0.5));
  CHECK(binary_metrics({2, 0, 0, -2}, y).auc == doctest::Approx(3.5 / 4));
  CHECK_THROWS_AS(binary_metrics({1, 2}, {1, 1}), InputError);
  CHECK_THROWS_AS(binary_metrics({}, {}), InputError);
  CHECK_THROWS_AS(binary_metrics({NAN, 1}, {1, -1}), InputError);
}

TEST_CASE("ROC CSV and PNG are written") {
  test::TempDir dir("roc");
  const auto roc = roc_curve({0.9, 0.1, -0.3, 0.2}, {1, 1, -1, -1});
  write_roc_csv(dir.file("r.csv"), roc);
  write_roc_png(dir.file("r.png"), {{"a", roc}}, "test");
  CHECK(std::filesystem::file_size(dir.file("r.csv")) > 20);
  CHECK(cv::imread(dir.file("r.png")).size() == cv::Size(640, 480));
}
