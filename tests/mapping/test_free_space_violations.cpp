#include <cmath>

#include <doctest/doctest.h>

#include "experiments/mapping/made_scene.hpp"
#include "mapping/free_space_violations.hpp"

using namespace tagalong;
using namespace tagalong::mapping;

namespace {
constexpr double kDeg = M_PI / 180.0;
scene::MadeScene wall_at(double x_m, double half_len_m) {
  scene::MadeScene s;
  s.walls.push_back({{x_m, -half_len_m}, {x_m, half_len_m}});
  return s;
}
}  // namespace

TEST_CASE("Points laid in the other scan's seen-free space are counted, both ways") {
  scene::ScanSpec spec;  // 361 beams over 180 deg, 8 m, no noise
  // The reference saw a wall 4 m ahead over +-45 deg; the current scan, from
  // the same pose, a wall 2 m ahead over +-26.6 deg.
  const ScanPoints ref = prepare_scan(scene::cast_scan(wall_at(4.0, 4.0), Pose2(), spec));
  const ScanPoints near = prepare_scan(scene::cast_scan(wall_at(2.0, 1.0), Pose2(), spec));
  REQUIRE(ref.size() > 150);
  REQUIRE(near.size() > 100);
  // Every point of the near wall lies where the reference's beams passed
  // through to 4 m; the reference's points lie behind the near wall (its
  // beams stopped short of them) or where it had no return: not counted.
  const FreeSpaceViolations v = free_space_violations(ref, near, Pose2());
  CHECK(v.violations == near.size());
  // The same scan at its own pose: nothing.
  CHECK(free_space_violations(ref, ref, Pose2()).violations == 0);
  // A wall seen from 1 m further back lies 1 m further away: at the true
  // motion nothing, at standing still its points lie 1 m behind the
  // reference's wall (not counted) while the reference's lie 1 m in front of
  // the current's (counted, within the current's field of view).
  const ScanPoints back = prepare_scan(scene::cast_scan(wall_at(4.0, 4.0), Pose2(-1.0, 0, 0), spec));
  CHECK(free_space_violations(ref, back, Pose2(-1.0, 0, 0)).violations == 0);
  const FreeSpaceViolations still = free_space_violations(ref, back, Pose2());
  CHECK(still.violations > 100);
}

TEST_CASE("A match turned into the walls lays more points in seen-free space than a right seed") {
  const auto room = scene::office_scene();
  scene::ScanSpec spec;
  const Pose2 a(-2.0, 0.0, 0.0), b(-1.4, 0.1, 5 * kDeg);
  const ScanPoints ref = prepare_scan(scene::cast_scan(room, a, spec));
  const ScanPoints cur = prepare_scan(scene::cast_scan(room, b, spec));
  const Pose2 truth = a.between(b);
  const Pose2 turned(truth.x_m, truth.y_m, truth.theta_rad + 15 * kDeg);
  CHECK(more_in_free_space(ref, cur, truth, turned, 10));
  CHECK_FALSE(more_in_free_space(ref, cur, turned, truth, 10));
  CHECK_FALSE(more_in_free_space(ref, cur, truth, truth, 0));  // equal counts: not more
}

TEST_CASE("A single point is in seen-free space where the three beams around it passed beyond it") {
  scene::ScanSpec spec;  // 361 beams over 180 deg (0.5 deg apart), 8 m, no noise
  // A wall 4 m ahead over +-45 deg: in front of it (by more than the margin)
  // is seen free, behind it and beyond the wall's ends (no return) is not.
  const ScanPoints ref = prepare_scan(scene::cast_scan(wall_at(4.0, 4.0), Pose2(), spec));
  CHECK(in_seen_free_space(ref, {2.0, 0.0}));
  CHECK(in_seen_free_space(ref, {3.8, 0.0}));         // 0.2 m in front: beyond the 0.15 m margin
  CHECK_FALSE(in_seen_free_space(ref, {3.9, 0.0}));   // 0.1 m in front: within it
  CHECK(in_seen_free_space(ref, {3.9, 0.0}, 0.05));   // with a 5 cm margin: free
  CHECK_FALSE(in_seen_free_space(ref, {5.0, 0.0}));   // behind the wall
  CHECK_FALSE(in_seen_free_space(ref, {1.0, 3.0}));   // 71.6 deg: no return there
  CHECK_FALSE(in_seen_free_space(ref, {-1.0, 0.0}));  // behind the sensor: outside the field of view
  // The mount places the sensor: a point given in the base frame is looked
  // up from the sensor, here 0.5 m ahead of the base (the wall 3.5 m from
  // the sensor, 4 m from the base).
  LaserScan mounted = scene::cast_scan(wall_at(4.0, 4.0), Pose2(0.5, 0, 0), spec);
  mounted.mount = Pose2(0.5, 0, 0);
  const ScanPoints m = prepare_scan(mounted);
  CHECK(in_seen_free_space(m, {3.8, 0.0}));
  CHECK_FALSE(in_seen_free_space(m, {3.9, 0.0}));
  CHECK_FALSE(in_seen_free_space(m, {0.3, 0.0}));     // behind the sensor, in front of the base
}
