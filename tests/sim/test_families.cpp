// Each scenario family in configs/scenarios produces what it claims.
#include <cmath>
#include <string>

#include <doctest/doctest.h>

#include "core/error.hpp"
#include "experiments/sim/camera_render.hpp"
#include "test_support.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sim/simulator.hpp"
#include "experiments/sim/suite.hpp"

using namespace tagalong;
using namespace tagalong::sim;

namespace {
std::string family_file(const std::string& name) {
  return std::string(TAGALONG_SOURCE_DIR) + "/configs/scenarios/" + name + ".yaml";
}
struct Run {
  Scenario s;
  Log log;
};
Run run(const std::string& name) {
  Run r;
  r.s = load_scenario(family_file(name));
  SimOptions opt;
  opt.camera = false;  // truth boxes are computed; JPEG frames are not needed here
  r.log = simulate(r.s, r.s.seed, opt);
  return r;
}
bool same(const Rgb& a, const Rgb& b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
int target_beams(const TruthFrame& t) {
  int n = 0;
  for (auto o : t.beam_owner) n += o == 0;
  return n;
}
}  // namespace

TEST_CASE("paper corridor: two pedestrians pass and the robot returns to its start") {
  const Run r = run("paper_corridor");
  CHECK(r.log.info.attributes.at("family") == "paper_corridor");
  CHECK(r.s.corridor.width_m == doctest::Approx(2.0));
  std::size_t max_others = 0, in_view = 0;
  for (const auto& t : r.log.truth) {
    max_others = std::max(max_others, t.others.size());
    in_view += t.other_in_view;
  }
  CHECK(max_others == 2);
  CHECK(in_view > 20);
  REQUIRE(r.log.info.attributes.count("return_start_s"));
  const Pose2& home = r.log.truth.front().robot_world;
  const Pose2& end = r.log.truth.back().robot_world;
  CHECK(std::hypot(end.x_m - home.x_m, end.y_m - home.y_m) < 0.3);
  double far = 0;
  for (const auto& t : r.log.truth) far = std::max(far, t.robot_world.x_m);
  CHECK(far > 10.0);
  CHECK(r.log.camera);
}

TEST_CASE("crossing: pedestrians cross between the robot and the target") {
  const Run r = run("crossing");
  int between = 0;
  for (const auto& t : r.log.truth) {
    REQUIRE(t.target);
    for (const auto& o : t.others) {
      // On the robot-target line of sight, nearer than the target.
      if (o.x_m <= 0.2 || o.x_m >= t.target->x_m - 0.1) continue;
      const double on_line = t.target->y_m * o.x_m / t.target->x_m;
      if (std::abs(o.y_m - on_line) < 0.3) ++between;
    }
  }
  CHECK(between >= 4);  // two crossings, ~0.5 s each at 10 Hz
}

TEST_CASE("look-alike: a pedestrian in the target's clothes is in view in most frames") {
  const Run r = run("lookalike");
  REQUIRE(r.s.people.size() == 2);
  CHECK(same(r.s.people[1].clothes.shirt, r.s.people[0].clothes.shirt));
  CHECK(same(r.s.people[1].clothes.trousers, r.s.people[0].clothes.trousers));
  std::size_t cam = 0, laser = 0;
  for (const auto& t : r.log.truth) {
    REQUIRE(t.others.size() == 1);
    cam += t.others[0].box_w_px > 0 && t.others[0].visible_fraction > 0.3f;
    for (auto o : t.beam_owner)
      if (o == 1) {
        ++laser;
        break;
      }
  }
  CHECK(cam > 0.7 * r.log.truth.size());
  CHECK(laser > 0.7 * r.log.truth.size());
}

TEST_CASE("static colour object: a box in the target's shirt colour is in the camera view") {
  const Run r = run("static_colour_object");
  REQUIRE(r.s.obstacles.size() == 1);
  const Obstacle& o = r.s.obstacles[0];
  CHECK(same(o.colour, r.s.people[0].clothes.shirt));
  const CameraModel cam = camera_model(r.s.camera);
  std::size_t seen = 0;
  for (const auto& t : r.log.truth) {
    const Eigen::Vector2d rel = t.robot_world.inverse() * Eigen::Vector2d(o.x_m, o.y_m);
    const auto uv = cam.project({rel.x(), rel.y(), 0.5 * o.height_m});
    seen += uv && uv->x() >= 0 && uv->x() < 640 && uv->y() >= 0 && uv->y() < 480;
  }
  CHECK(seen > 0.3 * r.log.truth.size());
}

TEST_CASE("occlusion: a passer-by hides the target from camera and laser for a while") {
  const Run r = run("occlusion");
  int hidden_cam = 0, hidden_laser = 0, visible = 0;
  for (const auto& t : r.log.truth) {
    REQUIRE(t.target);
    if (t.target->visible_fraction < 0.3f) ++hidden_cam;
    if (t.target->visible_fraction > 0.9f) ++visible;
    if (target_beams(t) == 0) ++hidden_laser;
  }
  CHECK(hidden_cam >= 5);
  CHECK(hidden_laser >= 3);
  CHECK(visible > 0.7 * r.log.truth.size());
}

TEST_CASE("return way: the new obstacle is absent on the way out and seen on the way back") {
  const Run r = run("return_obstacle");
  REQUIRE(r.s.obstacles.size() == 1);
  const Obstacle& o = r.s.obstacles[0];
  const double back_s = std::stod(r.log.info.attributes.at("return_start_s"));
  CHECK(back_s > o.appear_s);
  int before = 0, after = 0;
  for (std::size_t k = 0; k < r.log.scans.size(); ++k) {
    const auto& sc = r.log.scans[k];
    const Pose2& rp = r.log.truth[k].robot_world;
    int on = 0;
    for (std::size_t i = 0; i < sc.size(); ++i) {
      if (!sc.is_valid(i) || r.log.truth[k].beam_owner[i] >= 0) continue;  // not the target's legs
      const Eigen::Vector2d p = rp * (sc.mount * sc.point(i));
      on += o.signed_distance(p.x(), p.y()) < 0.05;
    }
    if (sc.stamp_s < o.appear_s) before += on;
    if (sc.stamp_s > back_s) after += on;
  }
  CHECK(before == 0);
  CHECK(after > 50);
  // The box stands on the outward trail: the trail passes within its footprint's reach.
  double trail_gap = 1e9, back_gap = 1e9;
  for (const auto& t : r.log.truth) {
    const double d = o.signed_distance(t.robot_world.x_m, t.robot_world.y_m);
    if (t.stamp_s < o.appear_s) trail_gap = std::min(trail_gap, d);
    if (t.stamp_s > back_s) back_gap = std::min(back_gap, d);
  }
  const auto& at = r.log.info.attributes;
  MESSAGE("planner: " << at.at("return_planner") << ", replanned at " << (at.count("return_replan_s") ? at.at("return_replan_s") : "-")
                      << " s; outward trail " << trail_gap << " m from the box, way back " << back_gap << " m");
  CHECK(trail_gap < 0.0);
  // The way back is planned (Laplace potential), re-planned once the laser
  // sees the box, and keeps the robot's radius clear of it; the robot gets home.
  CHECK(at.at("return_planner") == "laplace");
  REQUIRE(at.count("return_replan_s"));
  const double replan_s = std::stod(at.at("return_replan_s"));
  CHECK(replan_s > back_s);
  CHECK(!at.at("return_path_0_m").empty());
  CHECK(!at.at("return_path_1_m").empty());
  CHECK(back_gap > 0.15);
  REQUIRE(at.count("return_end_s"));
  const Pose2& end = r.log.truth.back().robot_world;
  CHECK(std::hypot(end.x_m - r.s.robot_start.x_m, end.y_m - r.s.robot_start.y_m) < 0.3);
}

TEST_CASE("the suite file loads every family and varies the draws") {
  const SuiteSpec suite = load_suite(family_file("suite"));
  CHECK(suite.scenario_files.size() == 6);
  std::vector<Scenario> fams;
  for (const auto& f : suite.scenario_files) fams.push_back(load_scenario(f));
  const SuiteItem a = suite_item(suite, fams, 0), b = suite_item(suite, fams, 1);
  CHECK(a.seed != b.seed);
  CHECK(a.file_name != b.file_name);
  // Look-alikes stay alike after recolouring.
  for (std::size_t i = 0; i < 40; ++i) {
    const SuiteItem it = suite_item(suite, fams, i);
    if (it.scenario.family != "lookalike") continue;
    CHECK(same(it.scenario.people[1].clothes.shirt, it.scenario.people[0].clothes.shirt));
  }
}

TEST_CASE("suite walkers steer around obstacles on their line instead of being dropped") {
  Scenario fam = load_scenario(family_file("paper_corridor"));
  Obstacle box;
  box.x_m = 10.0, box.y_m = 0.0, box.size_x_m = 0.6, box.size_y_m = 0.6, box.height_m = 1.0;
  fam.obstacles = {box};
  SuiteSpec suite;
  suite.file = "test";
  suite.weights = {1.0};
  suite.extra_pedestrians_max = 3;
  int walkers = 0, detoured = 0;
  for (std::size_t i = 0; i < 30; ++i) {
    const SuiteItem it = suite_item(suite, {fam}, i);
    for (std::size_t k = fam.people.size(); k < it.scenario.people.size(); ++k) {
      const auto& w = it.scenario.people[k].waypoints;
      ++walkers;
      detoured += w.size() > 2;
      // Every leg of the way keeps a body's clearance from the box.
      for (std::size_t j = 1; j < w.size(); ++j)
        for (double u = 0; u <= 1.0; u += 0.01)
          CHECK(box.signed_distance(w[j - 1].x_m + u * (w[j].x_m - w[j - 1].x_m),
                                    w[j - 1].y_m + u * (w[j].y_m - w[j - 1].y_m)) >= 0.2);
    }
  }
  CHECK(walkers > 20);   // about 1.5 per log are drawn
  CHECK(detoured > 5);   // most lines along a 2 m corridor meet a box in the middle
}

TEST_CASE("ETH replay: real hotel walkers share the hall with the target and meet the robot") {
  const std::string data = REQUIRE_SHARED_DATA("trajectories");
  Scenario s = load_scenario(family_file("eth_replay"));
  SimOptions opt;
  opt.camera = false;
  opt.data_dir = data.substr(0, data.size() - std::string("/trajectories").size());
  const Log log = simulate(s, s.seed, opt);
  std::size_t with_walkers = 0, oncoming = 0, walker_beams = 0;
  for (const auto& t : log.truth) {
    with_walkers += !t.others.empty();
    for (const auto& o : t.others) oncoming += o.vx_mps < -0.3 && o.x_m > 0;
    for (auto b : t.beam_owner) walker_beams += b > 0;
  }
  CHECK(with_walkers > 0.5 * log.truth.size());
  CHECK(oncoming > 20);       // the two pairs walk towards the robot
  CHECK(walker_beams > 500);  // and the laser sees their legs
}

TEST_CASE("ETH replay without the data: a clear error naming the trajectory file") {
  Scenario s = load_scenario(family_file("eth_replay"));
  SimOptions opt;
  opt.camera = false;
  opt.data_dir = std::string(TAGALONG_BINARY_DIR) + "/no-such-data";
  for (auto& p : s.people) p.trajectory.file = p.replay ? "absent/" + p.trajectory.file : p.trajectory.file;
  try {
    simulate(s, 1, opt);
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(std::string(e.field()) == "people[1].trajectory.file");
  }
}
