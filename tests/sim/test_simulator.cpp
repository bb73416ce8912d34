#include <cmath>
#include <fstream>
#include <sstream>

#include <doctest/doctest.h>

#include "core/error.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sim/simulator.hpp"
#include "io/map_io.hpp"
#include <filesystem>
#include "sim_test_util.hpp"

using namespace tagalong;
using namespace tagalong::sim;

namespace {
// Every number of a log in a byte string, to compare runs exactly.
std::string serialise(const Log& log) {
  std::ostringstream o;
  auto put = [&](const void* p, std::size_t n) { o.write(static_cast<const char*>(p), std::streamsize(n)); };
  for (const auto& s : log.scans) {
    put(&s.stamp_s, sizeof s.stamp_s);
    put(s.ranges_m.data(), s.ranges_m.size() * sizeof(float));
  }
  for (const auto& od : log.odometry) put(&od.pose, sizeof od.pose);
  for (const auto& t : log.truth) {
    put(&t.robot_world, sizeof t.robot_world);
    put(t.beam_owner.data(), t.beam_owner.size() * 2);
    if (t.target) put(&*t.target, sizeof *t.target);
    for (const auto& p : t.others) put(&p, sizeof p);
  }
  for (const auto& f : log.frames) put(f.data.data(), f.data.size());
  for (const auto& [k, v] : log.info.attributes) o << k << v;
  return o.str();
}

std::string error_field(const std::string& path, const SimOptions& opt = {}) {
  try {
    simulate(load_scenario(path), 1, opt);
  } catch (const InputError& e) {
    return e.field();
  }
  return "<no error>";
}
}  // namespace

TEST_CASE("the robot follows the target at about the follow distance") {
  test::TempDir tmp("sim");
  const Scenario s = load_scenario(test::small_scenario(tmp, "s.yaml", "camera: {enabled: false}\n"));
  const Log log = simulate(s, 7);
  REQUIRE(log.scans.size() == 201);
  REQUIRE(log.truth.size() == 201);
  CHECK(log.odometry.size() == 201);
  CHECK(log.info.attributes.at("family") == "test");
  const TruthFrame& last = log.truth.back();
  REQUIRE(last.target);
  CHECK(std::hypot(last.target->x_m, last.target->y_m) == doctest::Approx(1.5).epsilon(0.1));
  CHECK(std::abs(last.target->y_m) < 0.2);
  // The robot never outruns the Pioneer's 0.4 m/s.
  for (const auto& od : log.odometry) CHECK(od.v_mps <= 0.4 + 1e-9);
  // The target is seen by the laser in nearly every frame and its beams lie
  // where truth says it is.
  int seen = 0;
  for (std::size_t k = 0; k < log.scans.size(); ++k) {
    const auto& sc = log.scans[k];
    const auto& tf = log.truth[k];
    bool any = false;
    for (std::size_t i = 0; i < sc.size(); ++i) {
      if (tf.beam_owner[i] != 0) continue;
      any = true;
      const Eigen::Vector2d p = sc.mount * sc.point(i);
      CHECK((p - Eigen::Vector2d(tf.target->x_m, tf.target->y_m)).norm() < 0.5);
    }
    seen += any;
  }
  CHECK(seen > 190);
  // The pedestrian walking towards the robot is in view for part of the run.
  int other = 0;
  for (const auto& tf : log.truth) other += tf.other_in_view;
  CHECK(other > 10);
  // Odometry drifts from the truth but stays close over 20 s.
  const Pose2 truth_motion = log.reference_poses.front().between(log.reference_poses.back());
  const Pose2 odo_motion = log.scan_odometry.front().between(log.scan_odometry.back());
  CHECK(std::abs(truth_motion.x_m - odo_motion.x_m) < 0.3);
  CHECK(truth_motion.x_m > 2.0);
}

TEST_CASE("the same seed gives the same log, another seed another") {
  test::TempDir tmp("sim");
  const Scenario s = load_scenario(test::small_scenario(tmp, "s.yaml", "camera: {enabled: false}\n"));
  const std::string a = serialise(simulate(s, 11)), b = serialise(simulate(s, 11)), c = serialise(simulate(s, 12));
  CHECK(a == b);
  CHECK(a != c);
}

TEST_CASE("bad scenarios fail naming the field") {
  test::TempDir tmp("sim");
  CHECK(error_field(test::small_scenario(tmp, "a.yaml", "lazer: {}\n")) == "lazer");
  CHECK(error_field(test::small_scenario(tmp, "b.yaml", "laser: {beamz: 3}\n")) == "laser.beamz");
  const std::string in_wall =
      "people:\n  - role: target\n    path: [{x_m: 3.0, y_m: 1.5}, {x_m: 6.0, y_m: 0.0}]\n";
  CHECK(error_field(test::small_scenario(tmp, "c.yaml", "", in_wall)) == "people[0].path[0]");
  const std::string through_box =
      "  obstacles: [{shape: box, x_m: 6.0, y_m: 0.0, size_x_m: 0.5, size_y_m: 0.5, height_m: 1.0}]\n";
  {
    // The obstacle sits on the target's path.
    const std::string p = tmp.file("d.yaml");
    std::ofstream f(p);
    f << "duration_s: 5\nworld:\n  corridor: {length_m: 20}\n" << through_box
      << "people:\n  - path: [{x_m: 2.0, y_m: 0.0}, {x_m: 10.0, y_m: 0.0}]\n";
    f.close();
    CHECK(error_field(p) == "people[0].path");
  }
  {
    std::ofstream(tmp.file("bad.txt")) << "1 2 3 not numbers\n";
    const std::string p = tmp.file("e.yaml");
    std::ofstream f(p);
    f << "duration_s: 5\nworld:\n  corridor: {length_m: 20}\n"
      << "people:\n  - path: [{x_m: 2.0, y_m: 0.0}, {x_m: 10.0, y_m: 0.0}]\n"
      << "  - role: pedestrian\n    trajectory: {file: bad.txt, id: 1}\n";
    f.close();
    CHECK(error_field(p) == "people[1].trajectory.file");
  }
  CHECK(error_field(test::small_scenario(tmp, "f.yaml", "camera: {z_m: 3.0}\n")) == "camera.z_m");
  CHECK(error_field(test::small_scenario(tmp, "g.yaml", "camera: {hfov_deg: 0}\n")) == "camera.hfov_deg");
  {
    const std::string p = tmp.file("h.yaml");
    std::ofstream f(p);
    f << "world:\n  corridor: {length_m: 20}\npeople:\n  - path: [{x_m: 2.0, y_m: 0.0}]\n"
      << "robot: {x_m: 0.5, y_m: 1.1}\n";
    f.close();
    CHECK(error_field(p) == "robot.x_m");
  }
}

TEST_CASE("replayed trajectory is mapped by offset, rotation and time window") {
  test::TempDir tmp("sim");
  // Pedestrian 4 walks along file +y at 1 m/s, sampled every 6 frames (0.4 s).
  {
    std::ofstream f(tmp.file("obsmat.txt"));
    for (int k = 0; k < 30; ++k)
      f << 600 + 6 * k << " 4 0.0 0 " << 0.4 * k << " 0 0 1.0\n";
  }
  const std::string p = tmp.file("r.yaml");
  {
    std::ofstream f(p);
    f << "duration_s: 6\ncamera: {enabled: false}\nworld:\n  corridor: {length_m: 20}\n"
      << "people:\n  - path: [{x_m: 3.0, y_m: 0.0}]\n"
      << "  - role: pedestrian\n    trajectory: {file: obsmat.txt, id: 4, offset_m: [12.0, 0.5], rotation_deg: 90,"
         " t0_s: 2.0, t1_s: 8.0, start_s: 1.0}\n";
  }
  const Scenario s = load_scenario(p);
  const SimWorld w = build_sim_world(s, {});
  // Rotated by 90 deg, file +y walks along world -x; window starts 2 s (2 m) in.
  CHECK_FALSE(w.people[1].at(0.5).exists);
  const PersonPose a = w.people[1].at(1.0);
  CHECK(a.pos_m.x() == doctest::Approx(12.0 - 2.0));
  CHECK(a.pos_m.y() == doctest::Approx(0.5));
  const PersonPose b = w.people[1].at(3.0);
  CHECK(b.pos_m.x() == doctest::Approx(8.0));
  CHECK(b.vel_mps.x() == doctest::Approx(-1.0));
}

TEST_CASE("a world loaded from a map file: rays meet its walls") {
  test::TempDir tmp("simmap");
  // A 6 m x 4 m room at 0.1 m with a one-cell wall all round.
  OccupancyGrid g(60, 40, 0.1, Cell::Free);
  for (int ix = 0; ix < 60; ++ix) g.at(ix, 0) = g.at(ix, 39) = Cell::Occupied;
  for (int iy = 0; iy < 40; ++iy) g.at(0, iy) = g.at(59, iy) = Cell::Occupied;
  io::write_map_server(g, tmp.file("room.yaml"));
  const std::string p = tmp.file("m.yaml");
  {
    std::ofstream f(p);
    f << "duration_s: 1\ncamera: {enabled: false}\nlaser: {noise_sigma_m: 0, mount_x_m: 0}\n"
      << "world: {map: room.yaml}\n"
      << "people:\n  - path: [{x_m: 4.0, y_m: 1.0}]\n"
      << "robot: {x_m: 2.0, y_m: 2.0, theta_deg: 90}\n";
  }
  const Log log = simulate(load_scenario(p), 1);
  const LaserScan& s = log.scans.front();
  // Facing +y from (2, 2): the top wall's inner face is at y = 3.9.
  CHECK(s.ranges_m[180] == doctest::Approx(1.9).epsilon(1e-4));
  // Beam 0 points to the robot's right, world +x: wall face at x = 5.9; beam 360 to -x: x = 0.1.
  CHECK(s.ranges_m[0] == doctest::Approx(3.9).epsilon(1e-4));
  CHECK(s.ranges_m[360] == doctest::Approx(1.9).epsilon(1e-4));
}

TEST_CASE("a real ETH trajectory replays as a pedestrian") {
  const std::string dir = REQUIRE_SHARED_DATA("trajectories");
  const std::string p = std::string(TAGALONG_BINARY_DIR) + "/test-tmp-eth.yaml";
  {
    std::ofstream f(p);
    f << "duration_s: 8\ncamera: {enabled: false}\nworld:\n  corridor: {length_m: 40, width_m: 20}\n"
      << "people:\n  - path: [{x_m: 2.0, y_m: 0.0}]\n"
      << "  - role: pedestrian\n    trajectory: {file: " << dir << "/eth/obsmat.txt, id: 1, offset_m: [5.0, -5.0]}\n";
  }
  const Log log = simulate(load_scenario(p), 1);
  std::size_t seen = 0;
  for (const auto& t : log.truth) seen += !t.others.empty();
  CHECK(seen > 5);
  std::filesystem::remove(p);
}

TEST_CASE("walkers dodge each other and the robot instead of walking through them") {
  test::TempDir tmp("sim");
  // Two walkers head-on on the same line, and a third straight at the robot,
  // which stands still (its target stands 1.5 m ahead of it).
  const std::string people =
      "people:\n"
      "  - role: target\n"
      "    path: [{x_m: 2.0, y_m: 0.0}]\n"
      "  - role: pedestrian\n"
      "    path: [{x_m: 4.0, y_m: 0.3}, {x_m: 16.0, y_m: 0.3, speed_mps: 1.0}]\n"
      "  - role: pedestrian\n"
      "    path: [{x_m: 16.0, y_m: 0.3}, {x_m: 4.0, y_m: 0.3, speed_mps: 1.0}]\n"
      "  - role: pedestrian\n"
      "    path: [{x_m: 12.0, y_m: -0.1}, {x_m: 0.2, y_m: -0.1, speed_mps: 0.8}]\n";
  auto closest = [&](bool avoid) {
    const std::string file = test::small_scenario(
        tmp, avoid ? "a.yaml" : "b.yaml",
        std::string("camera: {enabled: false}\navoid_collisions: ") + (avoid ? "true" : "false") + "\n", people);
    const Log log = simulate(load_scenario(file), 1);
    double people_m = 1e9, robot_m = 1e9;
    for (const auto& t : log.truth) {
      std::vector<Eigen::Vector2d> p;  // robot frame
      for (const auto& o : t.others) p.emplace_back(o.x_m, o.y_m);
      for (std::size_t i = 0; i < p.size(); ++i) {
        robot_m = std::min(robot_m, p[i].norm());
        for (std::size_t j = i + 1; j < p.size(); ++j) people_m = std::min(people_m, (p[i] - p[j]).norm());
      }
    }
    return std::make_pair(people_m, robot_m);
  };
  const auto [people_off, robot_off] = closest(false);
  const auto [people_on, robot_on] = closest(true);
  MESSAGE("closest people / robot: " << people_off << " / " << robot_off << " m without avoidance, " << people_on
                                     << " / " << robot_on << " m with");
  // Without avoidance the scripted lines cross: the walkers meet head-on
  // and the third walks through the robot.
  CHECK(people_off < 0.1);
  CHECK(robot_off < 0.15);
  // With it nobody comes closer than about two body radii (0.5 m) or
  // a body radius plus the robot's (0.55 m).
  CHECK(people_on > 0.4);
  CHECK(robot_on > 0.45);
}
