// toolkit/robot: the new-obstacle rule on hand-made scans, the mission's
// refusals, and the whole mission in closed loop with the simulator against
// the simulator's ground truth (the obstacle's true position, the true start).
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "experiments/mission/closed_loop.hpp"
#include "experiments/sim/scenario.hpp"
#include "robot/mission.hpp"
#include "robot/new_obstacles.hpp"
#include "test_support.hpp"

using namespace tagalong;

namespace {

// A w x h cell grid at 5 cm: walls on the border, free inside.
OccupancyGrid walled(int w, int h) {
  OccupancyGrid g(w, h, 0.05, Cell::Free);
  for (int i = 0; i < w; ++i) g.at(i, 0) = g.at(i, h - 1) = Cell::Occupied;
  for (int i = 0; i < h; ++i) g.at(0, i) = g.at(w - 1, i) = Cell::Occupied;
  return g;
}

// A 4 m x 4 m room.
OccupancyGrid room() { return walled(80, 80); }

// `beams` beams over -90..90 deg, none returning.
LaserScan empty_scan(int beams) {
  LaserScan s;
  s.angle_min_rad = float(-M_PI / 2);
  s.angle_increment_rad = float(M_PI / (beams - 1));
  s.range_max_m = 8.0f;
  s.ranges_m.assign(std::size_t(beams), 8.0f);
  s.valid.assign(std::size_t(beams), 0);
  return s;
}

LaserScan scan_like() { return empty_scan(361); }

// 181 beams over -90..90 deg; only the straight-ahead beam returns, at `range_m`.
LaserScan one_beam(double range_m) {
  LaserScan s = empty_scan(181);
  s.ranges_m[90] = float(range_m);
  s.valid[90] = 1;
  return s;
}

}  // namespace

TEST_CASE("new obstacles: a return that stays 8 of 10 scans in free space is reported once; walkers and walls are not") {
  robot::NewObstacleOptions o;  // 8 of 10, 4 m, 0.15 m from walls
  const Pose2 robot(1.0, 2.025, 0.0);  // beams end mid-cell
  SUBCASE("a standing object, hit every scan: reported at the 8th scan, once") {
    robot::NewObstacleDetector d(room(), o);
    for (int k = 1; k <= 7; ++k) CHECK(d.update(one_beam(1.525), robot).empty());
    const auto c = d.update(one_beam(1.525), robot);
    REQUIRE(c.size() == 1);
    CHECK(c[0] == Eigen::Vector2i(50, 40));  // (2.525, 2.025) m
    for (int k = 0; k < 5; ++k) CHECK(d.update(one_beam(1.525), robot).empty());
    CHECK(d.reported() == 1);
  }
  SUBCASE("two misses among ten scans still count") {
    robot::NewObstacleDetector d(room(), o);
    int reported_at = -1;
    for (int k = 1; k <= 10; ++k) {
      const bool miss = k == 3 || k == 6;
      if (!d.update(miss ? one_beam(7.9) : one_beam(1.525), robot).empty()) reported_at = k;
    }
    CHECK(reported_at == 10);
  }
  SUBCASE("three misses in the window: not yet") {
    robot::NewObstacleDetector d(room(), o);
    bool any = false;
    for (int k = 1; k <= 10; ++k) any |= !d.update((k % 3 == 0) ? one_beam(7.9) : one_beam(1.525), robot).empty();
    CHECK_FALSE(any);  // scans 3, 6, 9 missed: 7 of 10
  }
  SUBCASE("a walker moving two cells a scan is never reported") {
    robot::NewObstacleDetector d(room(), o);
    bool any = false;
    for (int k = 0; k < 20; ++k) any |= !d.update(one_beam(0.5 + 0.1 * k), robot).empty();
    CHECK_FALSE(any);
  }
  SUBCASE("a return next to a wall (drift) or beyond the range is not an obstacle") {
    robot::NewObstacleDetector d(room(), o);
    bool any = false;
    for (int k = 0; k < 20; ++k) any |= !d.update(one_beam(2.88), robot).empty();  // 0.07 m from the wall cells
    robot::NewObstacleOptions near = o;
    near.max_range_m = 1.0;
    robot::NewObstacleDetector d2(room(), near);
    for (int k = 0; k < 20; ++k) any |= !d2.update(one_beam(1.525), robot).empty();
    CHECK_FALSE(any);
  }
}

TEST_CASE("mission options: configs/paper.yaml's mission section equals the defaults; bad values are refused") {
  const auto cfg = ConfigReader::load(std::string(TAGALONG_SOURCE_DIR) + "/configs/paper.yaml");
  const robot::MissionOptions a = robot::MissionOptions::from_yaml(cfg), d;
  CHECK(a.new_obstacles.max_range_m == d.new_obstacles.max_range_m);
  CHECK(a.new_obstacles.wall_margin_m == d.new_obstacles.wall_margin_m);
  CHECK(a.new_obstacles.persist_scans == d.new_obstacles.persist_scans);
  CHECK(a.new_obstacles.window_scans == d.new_obstacles.window_scans);
  CHECK(a.footprint_radius_m == d.footprint_radius_m);
  CHECK(a.new_obstacle_path_margin_m == d.new_obstacle_path_margin_m);
  CHECK(a.localize_on_return == d.localize_on_return);
  CHECK(a.localize.max_correction_m == d.localize.max_correction_m);
  CHECK(a.localize.max_correction_rad == doctest::Approx(d.localize.max_correction_rad));
  CHECK(a.localize.max_range_m == d.localize.max_range_m);
  CHECK(a.localize.odometry_sigma_rel == d.localize.odometry_sigma_rel);
  CHECK(a.localize.heading_drift_radps == doctest::Approx(d.localize.heading_drift_radps).epsilon(0.01));
  CHECK(a.localize.match_covariance_scale == d.localize.match_covariance_scale);
  CHECK(a.localize.gate_chi2 == d.localize.gate_chi2);
  CHECK_THROWS_WITH(robot::MissionOptions::from_yaml(
                        ConfigReader(YAML::Load("{mission: {new_obstacle_persist_scans: 12}}"), "m.yaml")),
                    doctest::Contains("new_obstacle_persist_scans"));
  CHECK_THROWS_AS(robot::MissionOptions::from_yaml(ConfigReader(YAML::Load("{mission: {persist: 1}}"), "m.yaml")),
                  InputError);
  for (const char* bad : {"{mission: {footprint_radius_m: 1.0e9}}", "{mission: {footprint_radius_m: -0.1}}",
                          "{mission: {footprint_radius_m: .nan}}"}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH(robot::MissionOptions::from_yaml(ConfigReader(YAML::Load(bad), "m.yaml")),
                      doctest::Contains("footprint_radius_m"));
  }
}

TEST_CASE("mission: no odometry means no way back, said in words; begin_return only while following") {
  robot::MissionOptions o;
  o.tracker.cues.on[tracking::kH] = o.tracker.cues.on[tracking::kC] = false;
  robot::Mission m(o, std::nullopt, nullptr);
  robot::SensorFrame f;
  f.scan = one_beam(1.525);
  CHECK_THROWS_AS(m.begin_return(), RuntimeError);  // idle
  m.start(f, {1.5, 0.0});
  CHECK(m.phase() == robot::MissionPhase::Follow);
  for (int k = 0; k < 5; ++k) m.step(f, 0.1);
  CHECK_FALSE(m.begin_return());
  CHECK(m.phase() == robot::MissionPhase::Failed);
  CHECK(m.message().find("odometry") != std::string::npos);
  const control::Twist t = m.step(f, 0.1);
  CHECK(t.v_mps == 0.0);
  CHECK(t.w_radps == 0.0);
}

namespace {

double distance_to_box(const Eigen::Vector2d& p, double cx, double cy, double hx, double hy) {
  const double dx = std::max(0.0, std::abs(p.x() - cx) - hx), dy = std::max(0.0, std::abs(p.y() - cy) - hy);
  return std::hypot(dx, dy);
}

}  // namespace

TEST_CASE("mission in closed loop (return_obstacle): follows, maps, plans home, drives round the new bin, arrives") {
  // configs/scenarios/return_obstacle.yaml: the target walks 2 -> 11 m along
  // a corridor; a 0.5 x 0.4 m bin appears at (6, 0) on the outward trail at
  // 27 s, after the robot passed it. Procedural figures (no shared data).
  const sim::Scenario s = sim::load_scenario(std::string(TAGALONG_SOURCE_DIR) + "/configs/scenarios/return_obstacle.yaml");
  REQUIRE(s.obstacles.size() == 1);
  const sim::Obstacle& bin = s.obstacles[0];
  robot::MissionOptions o;
  o.tracker.cues.on[tracking::kH] = false;  // no model in the tests: L+C
  mission::ClosedLoopOptions lo;
  const auto r = mission::run_closed_loop(s, s.seed, o, nullptr, lo);
  INFO("message: " << r.message);
  REQUIRE(r.phase == robot::MissionPhase::Home);
  CHECK(r.home_error_m < 0.3);
  CHECK(r.follow_error_mean_m < 0.3);
  CHECK(r.follow_frames_in_view > 200);
  CHECK(r.stats.losses == 0);
  CHECK(r.stats.first_plan.ok());
  CHECK(r.stats.replan_ms.size() >= 1);
  CHECK(r.stats.new_obstacle_cells >= 1);
  double closest_m = 1e9;
  for (const auto& f : r.frames)
    if (f.t_s >= bin.appear_s)
      closest_m = std::min(closest_m, distance_to_box(f.robot_world.translation(), bin.x_m, bin.y_m,
                                                       0.5 * bin.size_x_m, 0.5 * bin.size_y_m));
  CHECK(closest_m > 0.1);  // the robot's centre kept clear of the bin

  SUBCASE("without the new-obstacle rule the same robot drives into the bin") {
    robot::MissionOptions blind = o;
    blind.new_obstacles.max_range_m = 1e-3;
    const auto b = mission::run_closed_loop(s, s.seed, blind, nullptr, lo);
    CHECK(b.stats.replan_ms.empty());
    double closest_blind_m = 1e9;
    for (const auto& f : b.frames)
      if (f.t_s >= bin.appear_s)
        closest_blind_m = std::min(closest_blind_m, distance_to_box(f.robot_world.translation(), bin.x_m, bin.y_m,
                                                                     0.5 * bin.size_x_m, 0.5 * bin.size_y_m));
    CHECK(closest_blind_m < 0.05);
  }
  SUBCASE("the same seed gives the same run") {
    sim::Scenario shorter = s;
    shorter.duration_s = 6.0;
    shorter.return_home = false;
    mission::ClosedLoopOptions quick = lo;
    quick.extra_s = 0;
    const auto a1 = mission::run_closed_loop(shorter, 3, o, nullptr, quick);
    const auto a2 = mission::run_closed_loop(shorter, 3, o, nullptr, quick);
    REQUIRE(a1.frames.size() == a2.frames.size());
    CHECK(a1.end_world.x_m == a2.end_world.x_m);
    CHECK(a1.end_world.y_m == a2.end_world.y_m);
    CHECK(a1.frames.back().estimate_base_m == a2.frames.back().estimate_base_m);
  }
}


TEST_CASE("map localizer: pulls a wrong pose onto the map in a room; in a featureless corridor keeps the length") {
  mapping::MappingOptions mo;
  SUBCASE("a 4 m x 3 m room: an error of (0.1, -0.06) m and 2 deg is corrected") {
    const OccupancyGrid g = walled(80, 60);
    robot::MapLocalizer loc(g, mo, {});
    const Pose2 truth(1.5, 1.4, 0.3);
    const LaserScan real = loc.virtual_scan(scan_like(), truth);
    REQUIRE(real.valid_count() > 300);
    loc.reset(Pose2(1.6, 1.34, 0.3 + 2.0 * M_PI / 180), 0.1, 3.0 * M_PI / 180);
    for (int k = 0; k < 15; ++k) loc.step(Pose2(), 0.1, real);
    CHECK(std::hypot(loc.pose().x_m - truth.x_m, loc.pose().y_m - truth.y_m) < 0.02);
    CHECK(std::abs(wrap_angle(loc.pose().theta_rad - truth.theta_rad)) < 0.3 * M_PI / 180);
  }
  SUBCASE("a 30 m corridor 2 m wide: the lateral and heading errors go, the length error stays") {
    const OccupancyGrid g = walled(600, 40);
    robot::MapLocalizer loc(g, mo, {});
    const Pose2 truth(15.0, 1.0, 0.0);
    const LaserScan real = loc.virtual_scan(scan_like(), truth);
    loc.reset(Pose2(15.2, 1.06, 1.5 * M_PI / 180), 0.1, 3.0 * M_PI / 180);
    for (int k = 0; k < 15; ++k) loc.step(Pose2(), 0.1, real);
    CHECK(std::abs(loc.pose().y_m - truth.y_m) < 0.01);
    CHECK(std::abs(wrap_angle(loc.pose().theta_rad - truth.theta_rad)) < 0.3 * M_PI / 180);
    CHECK(std::abs(loc.pose().x_m - 15.2) < 0.02);  // the corridor cannot tell: odometry keeps it
  }
  SUBCASE("a prior that rules the error out refuses the match (the gate)") {
    const OccupancyGrid g = walled(80, 60);
    robot::MapLocalizer loc(g, mo, {});
    const LaserScan real = loc.virtual_scan(scan_like(), Pose2(1.5, 1.4, 0.3));
    loc.reset(Pose2(1.6, 1.34, 0.3), 0.005, 0.002);  // 5 mm: 0.12 m off is 20 sigma
    const auto r = loc.step(Pose2(), 0.1, real);
    CHECK(r.match.ok);
    CHECK_FALSE(r.corrected);
    CHECK(r.mahalanobis2 > 11.34);
    CHECK(loc.pose().x_m == doctest::Approx(1.6));
  }
}
