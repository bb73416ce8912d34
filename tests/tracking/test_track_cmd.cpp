#include <fstream>
#include <nlohmann/json.hpp>

#include <doctest/doctest.h>

#include "experiments/tracking/synthetic_scene.hpp"
#include "experiments/tracking/track_run.hpp"
#include "io/log_hdf5.hpp"
#include "io/log_reader.hpp"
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

TEST_CASE("Tracking streamed from the HDF5 file equals tracking the loaded log; out-of-view truth is left out") {
  test::TempDir tmp("track-stream");
  Log log = synth::make_log(two_people(30));
  // The target walks behind the scanner for the last 5 scans (as when the
  // robot turns home): those frames have no tracking answer.
  for (std::size_t k = 25; k < log.truth.size(); ++k)
    if (log.truth[k].target) log.truth[k].target->x_m = -2.0;
  io::write_log_hdf5(log, tmp.file("walk.h5"));
  const track::RunOptions opt = track::load_run_options("", "");
  std::vector<track::FrameRecord> a, b;
  const track::RunMetrics ma = track::run_log(io::read_log_hdf5(tmp.file("walk.h5")), opt, &a);
  const auto src = io::open_log(tmp.file("walk.h5"));
  const track::RunMetrics mb = track::run_source(*src, opt, &b);
  REQUIRE(a.size() == 29);
  REQUIRE(b.size() == a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    CHECK(a[k].index == b[k].index);
    CHECK(a[k].estimate_m.x() == b[k].estimate_m.x());
    CHECK(a[k].estimate_m.y() == b[k].estimate_m.y());
    CHECK(a[k].has_truth == (a[k].index < 25));
  }
  CHECK(ma.truth_frames == 24);  // scans 1..24
  CHECK(mb.mean_error_m == ma.mean_error_m);
  CHECK(ma.mean_error_m < 0.3);
}

TEST_CASE("Runs stepped together over one pass of a log equal each run alone; a failing run leaves the others") {
  test::TempDir tmp("track-together");
  io::write_log_hdf5(synth::make_log(two_people(20)), tmp.file("walk.h5"));
  std::vector<track::RunOptions> opts;
  for (const char* cues : {"L", "C", "L+C", "L+H"}) {
    track::RunOptions o = track::load_run_options("", "");
    o.tracker.cues = tracking::CueSet::parse(cues);
    o.tracker.seed = 11 + opts.size();
    opts.push_back(o);
  }
  // No model: the L+H run cannot be built; its slot carries the reason.
  const auto src = io::open_log(tmp.file("walk.h5"));
  const auto together = track::run_source_together(*src, opts);
  REQUIRE(together.size() == 4);
  CHECK_FALSE(together[3].metrics);
  CHECK(together[3].error.find("--model") != std::string::npos);
  for (std::size_t k = 0; k < 3; ++k) {
    REQUIRE(together[k].metrics);
    const auto alone_src = io::open_log(tmp.file("walk.h5"));
    const track::RunMetrics alone = track::run_source(*alone_src, opts[k]);
    const track::RunMetrics& t = *together[k].metrics;
    CHECK(t.frames == 19);
    CHECK(t.frames == alone.frames);
    CHECK(t.table1_frames == alone.table1_frames);
    CHECK(t.table1_hits == alone.table1_hits);
    CHECK(t.mean_error_m == alone.mean_error_m);  // bit for bit: the same computation
    CHECK(t.p95_error_m == alone.p95_error_m);
    CHECK(t.swaps == alone.swaps);
    CHECK(t.losses == alone.losses);
  }
  // Different cue sets do differ (the test would not notice a shared tracker).
  CHECK(together[0].metrics->mean_error_m != together[1].metrics->mean_error_m);
}
