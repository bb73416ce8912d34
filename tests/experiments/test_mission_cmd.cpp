// `tagalong mission` end to end on a short made scenario, and its refusals.
#include <doctest/doctest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

using namespace tagalong;
namespace fs = std::filesystem;

TEST_CASE("tagalong mission: a short made corridor run comes home and writes its files; bad input exits 2") {
  test::TempDir tmp("missioncmd");
  {
    std::ofstream f(tmp.file("short.yaml"));
    f << "name: short\nseed: 2\nduration_s: 14\n"
         "world: {corridor: {length_m: 8, width_m: 2.0}}\n"
         "people:\n  - role: target\n    clothes: {shirt: [200, 60, 40], trousers: [40, 40, 60]}\n"
         "    path: [{x_m: 2.0, y_m: 0.0}, {x_m: 5.0, y_m: 0.0, speed_mps: 0.4}]\n"
         "robot: {x_m: 0.5, y_m: 0.0, return_home: true}\n";
    std::ofstream c(tmp.file("lc.yaml"));
    c << "tracking: {cues: L+C}\n";
  }
  const std::string out = tmp.file("out");
  const int rc = test::run_tagalong("mission " + tmp.file("short.yaml") + " --config " + tmp.file("lc.yaml") +
                                        " --data " + tmp.file("none") + " --json --out " + out,
                                    tmp.file("stdout.json"));
  REQUIRE(rc == 0);
  const auto j = nlohmann::json::parse(test::read_text(tmp.file("stdout.json")));
  CHECK(j["phase"] == "home");
  CHECK(j["plan_status"] == "ok");
  CHECK(j["home_error_m"].get<double>() < 0.3);
  CHECK(j["follow_error_mean_m"].get<double>() < 0.3);
  CHECK(j["cues"] == "L+C");
  // The robot followed 3 m and came back: the plan is about that long.
  CHECK(j["plan_length_m"].get<double>() > 1.5);
  CHECK(j["plan_length_m"].get<double>() < 5.0);
  for (const char* f : {"trajectory.csv", "mission_map.png", "summary.json", "map.yaml", "map.pgm"})
    CHECK_MESSAGE(fs::exists(fs::path(out) / f), f);
  CHECK(nlohmann::json::parse(test::read_text((fs::path(out) / "summary.json").string())) == j);

  CHECK(test::run_tagalong("mission " + tmp.file("missing.yaml") + " --out " + out) == 2);
  {
    std::ofstream f(tmp.file("bad.yaml"));
    f << "mission: {new_obstacle_window_scans: 40}\ntracking: {cues: L}\n";
  }
  CHECK(test::run_tagalong("mission " + tmp.file("short.yaml") + " --config " + tmp.file("bad.yaml") + " --out " + out) == 2);
  // H named explicitly without a model.
  {
    std::ofstream f(tmp.file("h.yaml"));
    f << "tracking: {cues: L+H}\n";
  }
  CHECK(test::run_tagalong("mission " + tmp.file("short.yaml") + " --config " + tmp.file("h.yaml") + " --out " + out) == 2);
}
