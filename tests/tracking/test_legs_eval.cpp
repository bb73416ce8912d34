#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include <doctest/doctest.h>

#include "experiments/tracking/legs_eval.hpp"
#include "experiments/tracking/synthetic_scene.hpp"
#include "laser/leg_detector.hpp"
#include "test_support.hpp"

using namespace tagalong;

TEST_CASE("Leg detection scoring: greedy matching, precision/recall at best F1, AP") {
  // Scan 1: labels at (1,0) and (2,0); detections 0.9 at (1.05,0) [TP],
  // 0.8 at (3,0) [FP], 0.7 at (2,0.1) [TP]. Scan 2: no labels, 0.85 FP.
  const std::vector<std::vector<legs::Scored>> det = {
      {{{1.05, 0}, 0.9}, {{3, 0}, 0.8}, {{2, 0.1}, 0.7}}, {{{5, 5}, 0.85}}};
  const std::vector<std::vector<Eigen::Vector2d>> lab = {{{1, 0}, {2, 0}}, {}};
  const auto r = legs::evaluate("t", det, lab, 0.15);
  // Ranked: TP(0.9) FP(0.85) FP(0.8) TP(0.7): precision 1, .5, .33, .5; recall .5 .5 .5 1.
  // Monotone precision: 1, .5, .5, .5 -> AP = .5 * 1 + .5 * .5 = 0.75.
  CHECK(r.labels == 2);
  CHECK(r.detections == 4);
  CHECK(r.ap == doctest::Approx(0.75));
  // F1: 0.667 at the first, 0.667 at the last (p .5, r 1): the first is kept.
  CHECK(r.precision == doctest::Approx(1.0));
  CHECK(r.recall == doctest::Approx(0.5));
}

TEST_CASE("Point AUC: the chance a positive outscores a negative, ties half") {
  // Pairs (pos, neg): 3 beats 2, 1, 0 (3); 1 loses to 2, ties 1 (0.5), beats 0 (1): 4.5 of 6.
  CHECK(legs::auc({3, 1}, {2, 1, 0}) == doctest::Approx(0.75));
  CHECK(legs::auc({0}, {1, 2}) == doctest::Approx(0.0));
  CHECK(std::isnan(legs::auc({}, {1})));
  CHECK(std::isnan(legs::auc({1}, {})));
}

TEST_CASE("Template and baseline leg detectors find the legs of a synthetic person") {
  synth::SceneOptions s;
  s.corridor_half_width_m = 0;
  synth::Person p;
  p.start_m = {2.0, 0.0};
  s.people = {p};  // standing: legs at (2, +-0.1)
  const LaserScan scan = synth::render_scan(s, 0.0, nullptr, 1);
  laser::LaserOptions o;
  const laser::LegTemplateMatcher m(o, scan.angle_increment_rad, 8.0);
  const auto d = laser::detect_legs(scan, m);
  REQUIRE(d.size() >= 2);
  // Both legs are among the four best detections (each within 0.1 m): legs
  // 0.2 m apart fall between the templates' stances, so the best placement
  // may put one leg a stride behind.
  for (const Eigen::Vector2d leg : {Eigen::Vector2d(2.0, 0.1), Eigen::Vector2d(2.0, -0.1)}) {
    double best = 1e9;
    for (std::size_t k = 0; k < 4 && k < d.size(); ++k) best = std::min(best, (d[k].xy_m - leg).norm());
    CHECK(best < 0.1);
  }
  const auto b = legs::baseline_legs(scan);
  CHECK(b.size() == 2);
}

TEST_CASE("tagalong legs-eval on the labelled leg_tracker bags") {
  const std::string dir = REQUIRE_SHARED_DATA("legs/labelled");
  test::TempDir tmp("legs");
  REQUIRE(test::run_tagalong("legs-eval --bags " + dir + " --json", tmp.file("o.json")) == 0);
  std::ifstream f(tmp.file("o.json"));
  const auto j = nlohmann::json::parse(f);
  REQUIRE(j["methods"].size() == 2);
  CHECK(j["methods"][0]["name"] == "templates");
  CHECK(j["methods"][1]["name"] == "baseline");
  for (const auto& m : j["methods"]) {
    CHECK(m["scans"].get<int>() > 100);
    for (const char* k : {"precision", "recall", "ap"}) {
      CHECK(m[k].get<double>() >= 0.0);
      CHECK(m[k].get<double>() <= 1.0);
    }
  }
  const double point_auc = j["methods"][0]["point_auc"].get<double>();
  CHECK(point_auc > 0.0);
  CHECK(point_auc < 1.0);
  CHECK(test::run_tagalong("legs-eval --bags " + tmp.file("none")) == 2);
}
