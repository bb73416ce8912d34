#include <cmath>

#include <doctest/doctest.h>

#include "core/config.hpp"
#include "experiments/tracking/synthetic_scene.hpp"
#include "test_support.hpp"
#include "tracking/tracker.hpp"

using namespace tagalong;
using namespace tagalong::tracking;

namespace {
cv::Mat frame_image(const Log& log, std::size_t i) {
  const auto& f = log.frames[i];
  return cv::Mat(f.height_px, f.width_px, CV_8UC3, const_cast<std::uint8_t*>(f.data.data())).clone();
}

struct Run {
  double mean_err = 0, max_err = 0;
  std::vector<Eigen::Vector2d> est;
  int losses = 0;
};

Run track(const Log& log, TrackerOptions opt) {
  Tracker tr(opt, log.camera, nullptr);
  cv::Mat img0 = frame_image(log, 0);
  const auto& t0 = *log.truth[0].target;
  tr.start(log.scans[0], &img0, {t0.x_m, t0.y_m});
  Run r;
  for (std::size_t i = 1; i < log.scans.size(); ++i) {
    cv::Mat img = frame_image(log, i);
    const auto fr = tr.step(log.scans[i], &img, nullptr, 0.1);
    const Eigen::Vector2d truth(log.truth[i].target->x_m, log.truth[i].target->y_m);
    const double e = (fr.estimate_m - truth).norm();
    r.mean_err += e;
    r.max_err = std::max(r.max_err, e);
    r.est.push_back(fr.estimate_m);
  }
  r.mean_err /= double(log.scans.size() - 1);
  r.losses = tr.losses();
  return r;
}
}  // namespace

TEST_CASE("The filter follows a synthetic straight walk within 0.2 m mean, 0.3 m worst (the laser sees the legs' near surface, 0.06-0.2 m before the body centre)") {
  synth::SceneOptions s;
  s.scans = 60;
  synth::Person target;
  target.id = 0;
  target.start_m = {1.5, -0.4};
  target.vel_mps = {0.5, 0.1};
  s.people = {target};
  const Log log = synth::make_log(s);
  TrackerOptions opt;
  opt.cues = CueSet::parse("L+C");
  for (std::string cues : {"L", "L+C"}) {
    CAPTURE(cues);
    opt.cues = CueSet::parse(cues);
    const Run r = track(log, opt);
    MESSAGE(cues << " mean " << r.mean_err << " max " << r.max_err);
    CHECK(r.mean_err < 0.2);
    CHECK(r.max_err < 0.3);
    CHECK(r.losses == 0);
  }
  // Colour alone keeps to the target's region too (it is the only person).
  opt.cues = CueSet::parse("C");
  CHECK(track(log, opt).mean_err < 0.3);
}

TEST_CASE("Same seed, same track; the H cue without a model is refused") {
  synth::SceneOptions s;
  s.scans = 20;
  synth::Person target;
  target.start_m = {2.0, 0.3};
  target.vel_mps = {0.3, -0.2};
  synth::Person other;
  other.id = 1;
  other.start_m = {2.5, -0.8};
  other.vel_mps = {0.0, 0.2};
  other.shirt_bgr = {200, 60, 40};
  s.people = {target, other};
  const Log log = synth::make_log(s);
  TrackerOptions opt;
  opt.cues = CueSet::parse("L+C");
  const Run a = track(log, opt), b = track(log, opt);
  REQUIRE(a.est.size() == b.est.size());
  for (std::size_t i = 0; i < a.est.size(); ++i) CHECK(a.est[i] == b.est[i]);
  opt.cues = CueSet::parse("L+H");
  CHECK_THROWS_AS(Tracker(opt, log.camera, nullptr), InputError);
}

TEST_CASE("Tracker options: paper.yaml equals the defaults, bad keys are refused") {
  const auto paper = ConfigReader::load(std::string(TAGALONG_SOURCE_DIR) + "/configs/paper.yaml");
  const auto o = TrackerOptions::from_yaml(paper);
  const TrackerOptions d;
  CHECK(o.cues.name() == d.cues.name());
  CHECK(o.d_a_mm == d.d_a_mm);
  CHECK(o.pf.sigma_mm == d.pf.sigma_mm);
  CHECK(o.pf.particles == d.pf.particles);
  CHECK(o.region.height_m == d.region.height_m);
  CHECK(o.eval_scope == d.eval_scope);
  CHECK(o.fusion_axis == d.fusion_axis);
  CHECK(o.fusion_stats == d.fusion_stats);
  CHECK(o.fusion_scale == d.fusion_scale);
  CHECK(o.hog_box_scale == d.hog_box_scale);
  CHECK(o.hog_box_raise == d.hog_box_raise);
  CHECK(o.hog_min_visible == d.hog_min_visible);
  CHECK(o.hog_snap == d.hog_snap);
  CHECK(TrackerOptions::from_yaml(ConfigReader(YAML::Load("{tracking: {fusion_scale: ranks, fusion_stats: observed}}"),
                                               "x.yaml"))
            .fusion_scale == FusionScale::kRanks);
  CHECK_THROWS_AS(TrackerOptions::from_yaml(ConfigReader(YAML::Load("{tracking: {fusion_scale: logit}}"), "x.yaml")),
                  InputError);
  CHECK_THROWS_AS(TrackerOptions::from_yaml(ConfigReader(YAML::Load("{tracking: {cues: Q}}"), "x.yaml")), InputError);
  CHECK_THROWS_AS(TrackerOptions::from_yaml(ConfigReader(YAML::Load("{tracking: {hog_box_raise: 0.7}}"), "x.yaml")),
                  InputError);
  CHECK_THROWS_AS(TrackerOptions::from_yaml(ConfigReader(YAML::Load("{tracking: {hog_min_visible: 1.5}}"), "x.yaml")),
                  InputError);
  CHECK_THROWS_AS(TrackerOptions::from_yaml(ConfigReader(YAML::Load("{tracking: {nope: 1}}"), "x.yaml")), InputError);
  CHECK_THROWS_AS(
      TrackerOptions::from_yaml(ConfigReader(YAML::Load("{tracking: {particle_filter: {sigma_mm: 0}}}"), "x.yaml")),
      InputError);
}
