#include <fstream>
#include <nlohmann/json.hpp>

#include <doctest/doctest.h>

#include "experiments/tracking/synthetic_scene.hpp"
#include "io/log_hdf5.hpp"
#include "test_support.hpp"

using namespace tagalong;

namespace {
synth::SceneOptions two_people(int scans) {
  synth::SceneOptions s;
  s.scans = scans;
  synth::Person target;
  target.start_m = {1.8, -0.3};
  target.vel_mps = {0.4, 0.1};
  synth::Person other;
  other.id = 1;
  other.start_m = {2.6, 0.9};
  other.vel_mps = {0.0, -0.1};
  other.shirt_bgr = {200, 150, 40};
  s.people = {target, other};
  return s;
}

std::size_t lines(const std::string& path) {
  std::ifstream f(path);
  std::size_t n = 0;
  for (std::string l; std::getline(f, l);) ++n;
  return n;
}
}  // namespace

TEST_CASE("tagalong track: frames, points, summary and figures of a synthetic log") {
  test::TempDir tmp("track");
  const Log log = synth::make_log(two_people(25));
  io::write_log_hdf5(log, tmp.file("walk.h5"));
  const std::string out = tmp.file("out");
  REQUIRE(test::run_tagalong("track " + tmp.file("walk.h5") + " --out " + out +
                             " --all-points --figures 2 --json", tmp.file("stdout.json")) == 0);
  CHECK(lines(out + "/frames.csv") == 25);  // header + 24 tracked scans
  CHECK(lines(out + "/points.csv") > 24 * 100);  // every point of every scan (361 beams, most valid)
  std::ifstream js(tmp.file("stdout.json"));
  const auto j = nlohmann::json::parse(js);
  CHECK(j["cues"] == "L+C");  // no model: H dropped
  CHECK(j["frames"] == 24);
  CHECK(j["mean_error_m"].get<double>() < 0.3);
  REQUIRE(j["figures"].size() == 4);
  for (const auto& f : j["figures"]) CHECK(test::fs::file_size(f.get<std::string>()) > 1000);

  // Bad input: a missing log, and an explicit H cue without a model.
  CHECK(test::run_tagalong("track " + tmp.file("none.h5") + " --out " + out) == 2);
  std::ofstream(tmp.file("h.yaml")) << "tracking: {cues: L+H}\n";
  CHECK(test::run_tagalong("track " + tmp.file("walk.h5") + " --config " + tmp.file("h.yaml") + " --out " + out) == 2);
}
