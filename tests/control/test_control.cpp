// toolkit/control: the velocity limits, the follow law, the arc kinematics
// and pure pursuit, checked by hand-computed values and closed loops with a
// known steady state.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "control/control_options.hpp"
#include "control/follow_controller.hpp"
#include "control/path_follower.hpp"
#include "control/unicycle.hpp"
#include "control/velocity_limits.hpp"
#include "core/error.hpp"
#include "test_support.hpp"

using namespace tagalong;
using namespace tagalong::control;

TEST_CASE("limit_twist clips speed and turn, limits acceleration, and stops on NaN") {
  ControlOptions o;  // 0.4 m/s, 1 rad/s, 0.5 m/s^2
  Twist t = limit_twist(o, {2.0, -3.0}, {0.0, 0.0}, 0.1);
  CHECK(t.v_mps == doctest::Approx(0.05));  // 0.5 m/s^2 * 0.1 s
  CHECK(t.w_radps == doctest::Approx(-1.0));
  t = limit_twist(o, {2.0, 0.2}, {0.38, 0.0}, 0.1);
  CHECK(t.v_mps == doctest::Approx(0.4));  // the speed limit, not 0.43
  CHECK(t.w_radps == doctest::Approx(0.2));
  t = limit_twist(o, {NAN, NAN}, {0.3, 0.5}, 0.1);
  CHECK(t.v_mps == doctest::Approx(0.25));  // braking, at the deceleration limit
  CHECK(t.w_radps == 0.0);
}

TEST_CASE("follow_command: proportional to the distance beyond the follow distance, never backwards") {
  ControlOptions o;  // 1.5 m, gains 0.8 and 1.5
  Twist t = follow_command(o, {3.0, 0.0});
  CHECK(t.v_mps == doctest::Approx(1.2));
  CHECK(t.w_radps == doctest::Approx(0.0));
  t = follow_command(o, {1.0, 0.0});  // too close: wait
  CHECK(t.v_mps == 0.0);
  t = follow_command(o, {2.0, 2.0});  // 45 deg left, 2.83 m away
  CHECK(t.v_mps == doctest::Approx(0.8 * (std::sqrt(8.0) - 1.5) * std::cos(M_PI / 4)));
  CHECK(t.w_radps == doctest::Approx(1.5 * M_PI / 4));
  t = follow_command(o, {-2.0, 0.001});  // behind: turn on the spot
  CHECK(t.v_mps == 0.0);
  CHECK(t.w_radps > 4.0);
  t = follow_command(o, {NAN, 1.0});
  CHECK(t.v_mps == 0.0);
  CHECK(t.w_radps == 0.0);
}

TEST_CASE("drive_arc: a straight line and a quarter circle") {
  Pose2 p = drive_arc(Pose2(1, 2, M_PI / 2), 0.5, 0.0, 2.0);
  CHECK(p.x_m == doctest::Approx(1.0));
  CHECK(p.y_m == doctest::Approx(3.0));
  // v = 1, w = pi/2 for 1 s: radius 2/pi, a quarter turn to the left.
  p = drive_arc(Pose2(0, 0, 0), 1.0, M_PI / 2, 1.0);
  CHECK(p.x_m == doctest::Approx(2.0 / M_PI));
  CHECK(p.y_m == doctest::Approx(2.0 / M_PI));
  CHECK(p.theta_rad == doctest::Approx(M_PI / 2));
}

TEST_CASE("following a person walking straight settles at follow_distance + v / speed_gain") {
  // P control on the distance: in steady state the robot matches the
  // person's speed v, which needs d - d0 = v / k.
  ControlOptions o;
  const double v_person = 0.3, dt = 0.02;
  Pose2 robot(0, 0, 0);
  Twist cur;
  Eigen::Vector2d person(1.0, 0.3);
  for (int k = 0; k < 3000; ++k) {  // 60 s
    person.x() += v_person * dt;
    cur = limit_twist(o, follow_command(o, robot.inverse() * person), cur, dt);
    robot = drive_arc(robot, cur.v_mps, cur.w_radps, dt);
  }
  const double d = (person - robot.translation()).norm();
  CHECK(d == doctest::Approx(1.5 + v_person / 0.8).epsilon(0.01));
  CHECK(cur.v_mps == doctest::Approx(v_person).epsilon(0.01));
  CHECK(std::abs(robot.y_m - 0.3) < 0.01);  // lined up behind the person
}

TEST_CASE("pure pursuit drives an L-shaped path home, close to the path, and stops there") {
  ControlOptions o;
  PathFollower f(o);
  std::vector<Eigen::Vector2d> path;
  for (int i = 0; i <= 40; ++i) path.push_back({0.1 * i, 0.0});  // 4 m east
  for (int i = 1; i <= 30; ++i) path.push_back({4.0, 0.1 * i});  // then 3 m north
  f.set_path(path);
  Pose2 robot(0, 0, 0);
  Twist cur;
  double worst_off_m = 0;
  int steps = 0;
  for (; steps < 5000 && !f.arrived(); ++steps) {
    cur = limit_twist(o, f.command(robot), cur, 0.02);
    robot = drive_arc(robot, cur.v_mps, cur.w_radps, 0.02);
    const double off = robot.x_m <= 4.0 ? std::min(std::abs(robot.y_m), std::abs(robot.x_m - 4.0))
                                         : std::hypot(robot.x_m - 4.0, std::max(0.0, -robot.y_m));
    worst_off_m = std::max(worst_off_m, off);
  }
  REQUIRE(f.arrived());
  CHECK((robot.translation() - Eigen::Vector2d(4.0, 3.0)).norm() < o.goal_tolerance_m + 0.02);
  // Cutting the corner is bounded by the lookahead.
  CHECK(worst_off_m < o.return_lookahead_m);
  // 7 m at 0.4 m/s is 17.5 s; the turn and the final approach cost a little more.
  CHECK(steps * 0.02 > 17.5);
  CHECK(steps * 0.02 < 30.0);
  const Twist after = f.command(robot);
  CHECK(after.v_mps == 0.0);
  CHECK(after.w_radps == 0.0);
  PathFollower none(o);
  CHECK(none.command(robot).v_mps == 0.0);
  CHECK_FALSE(none.arrived());
}

TEST_CASE("configs/paper.yaml control section equals the built-in defaults; bad values are refused") {
  const auto cfg = ConfigReader::load(std::string(TAGALONG_SOURCE_DIR) + "/configs/paper.yaml");
  const ControlOptions a = ControlOptions::from_yaml(cfg.child("control")), d;
  CHECK(a.max_speed_mps == d.max_speed_mps);
  CHECK(a.max_turn_radps == d.max_turn_radps);
  CHECK(a.max_accel_mps2 == d.max_accel_mps2);
  CHECK(a.follow_distance_m == d.follow_distance_m);
  CHECK(a.speed_gain == d.speed_gain);
  CHECK(a.turn_gain == d.turn_gain);
  CHECK(a.return_lookahead_m == d.return_lookahead_m);
  CHECK(a.goal_tolerance_m == d.goal_tolerance_m);
  CHECK_THROWS_AS(ControlOptions::from_yaml(ConfigReader(YAML::Load("{speed: 1}"), "c.yaml")), InputError);
  CHECK_THROWS_WITH(ControlOptions::from_yaml(ConfigReader(YAML::Load("{max_speed_mps: -1}"), "c.yaml")),
                    doctest::Contains("max_speed_mps"));
}
