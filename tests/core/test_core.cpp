#include <cmath>
#include <fstream>

#include <doctest/doctest.h>

#include "core/camera_model.hpp"
#include "core/config.hpp"
#include "core/laser_scan.hpp"
#include "core/occupancy_grid.hpp"
#include "core/pose2.hpp"
#include "core/rng.hpp"
#include "test_support.hpp"

using namespace tagalong;

TEST_CASE("Pose2 composition and inverse") {
  const Pose2 a(1.0, 2.0, M_PI / 2);
  const Pose2 b(1.0, 0.0, 0.0);
  const Pose2 c = a * b;  // one metre along a's x, which points along world y
  CHECK(c.x_m == doctest::Approx(1.0));
  CHECK(c.y_m == doctest::Approx(3.0));
  const Pose2 id = a * a.inverse();
  CHECK(std::abs(id.x_m) < 1e-12);
  CHECK(std::abs(id.theta_rad) < 1e-12);
  const Pose2 d = a.between(c);
  CHECK(d.x_m == doctest::Approx(1.0));
  CHECK(std::abs(d.y_m) < 1e-12);
  CHECK(wrap_angle(3 * M_PI) == doctest::Approx(-M_PI));
}

TEST_CASE("LaserScan marks NaN, infinite, negative and beyond-max ranges invalid") {
  LaserScan s;
  s.range_min_m = 0.1f;
  s.range_max_m = 8.0f;
  s.ranges_m = {1.0f, NAN, INFINITY, -1.0f, 9.0f, 0.05f, 8.0f, 7.9f};
  CHECK(s.sanitize() == 6);
  CHECK(s.is_valid(0));
  CHECK(s.is_valid(7));
  for (int i = 1; i <= 6; ++i) CHECK_FALSE(s.is_valid(i));
}

TEST_CASE("CameraModel projects a point on the optical axis to the principal point and back") {
  CameraModel cam(CameraModel::from_fov(640, 480, 70.0 * M_PI / 180.0), CameraMount{});
  CHECK(cam.horizontal_fov_rad() == doctest::Approx(70.0 * M_PI / 180.0));
  const auto uv = cam.project({3.0, 0.0, 0.8});
  REQUIRE(uv);
  CHECK(uv->x() == doctest::Approx(319.5));
  CHECK(uv->y() == doctest::Approx(239.5));
  // A point 1 m to the left (base +y) lands left of centre by fx/3.
  const auto left = cam.project({3.0, 1.0, 0.8});
  REQUIRE(left);
  CHECK(left->x() == doctest::Approx(319.5 - cam.intrinsics().fx_px / 3.0));
  // Foot point of a person 4 m ahead projects below centre; back-projection to
  // the floor recovers it.
  const auto foot = cam.project({4.0, 0.5, 0.0});
  REQUIRE(foot);
  CHECK(foot->y() > 239.5);
  const auto back = cam.backproject_to_plane(*foot, 0.0);
  REQUIRE(back);
  CHECK(back->x() == doctest::Approx(4.0));
  CHECK(back->y() == doctest::Approx(0.5));
  CHECK_FALSE(cam.project({-1.0, 0.0, 0.8}));
}

TEST_CASE("OccupancyGrid cell lookup") {
  OccupancyGrid g(10, 5, 0.1, Cell::Free);
  g.origin_m = {-0.5, 0.0};
  CHECK(g.cell_of({-0.45, 0.05}) == Eigen::Vector2i(0, 0));
  CHECK(g.cell_of({0.41, 0.49}) == Eigen::Vector2i(9, 4));
  CHECK(g.occupied(-1, 0));
  g.at(3, 2) = Cell::Occupied;
  CHECK(g.count(Cell::Occupied) == 1);
  CHECK(g.cell_center(3, 2).x() == doctest::Approx(-0.15));
  // Points far off the grid (beyond int's range) and NaN land off it, never on it.
  CHECK(g.cell_of({-0.55, 0.05}) == Eigen::Vector2i(-1, 0));
  CHECK_FALSE(g.in_bounds(g.cell_of({1e300, 0.05}).x(), 0));
  CHECK_FALSE(g.in_bounds(g.cell_of({-1e300, 0.05}).x(), 0));
  CHECK_FALSE(g.in_bounds(0, g.cell_of({0.0, std::nan("")}).y()));
  CHECK(floor_to_cell(-0.5) == -1);
  CHECK(floor_to_cell(2.999) == 2);
  CHECK(floor_to_cell(1e300) > 1000000);
}

TEST_CASE("ConfigReader merges a base file and names bad keys") {
  test::TempDir tmp("cfg");
  std::ofstream(tmp.file("base.yaml")) << "a:\n  x: 1\n  y: 2\nb: 3\n";
  std::ofstream(tmp.file("over.yaml")) << "base: base.yaml\na:\n  y: 5\n";
  const ConfigReader cfg = ConfigReader::load(tmp.file("over.yaml"));
  CHECK(cfg.child("a").get_or("x", 0) == 1);
  CHECK(cfg.child("a").get_or("y", 0) == 5);
  CHECK(cfg.get_or("b", 0) == 3);
  CHECK_THROWS_AS(cfg.child("a").allow_only({"x"}), InputError);
  std::ofstream(tmp.file("bad.yaml")) << "a:\n  x: notanumber\n";
  const ConfigReader bad = ConfigReader::load(tmp.file("bad.yaml"));
  int x = 0;
  try {
    bad.child("a").get("x", x);
    FAIL("expected an error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("a.x") != std::string::npos);
    CHECK(std::string(e.what()).find("bad.yaml") != std::string::npos);
  }
  CHECK_THROWS_AS(ConfigReader::load(tmp.file("missing.yaml")), InputError);
}

TEST_CASE("derive_seed separates streams deterministically") {
  CHECK(derive_seed(1, 2) == derive_seed(1, 2));
  CHECK(derive_seed(1, 2) != derive_seed(1, 3));
  CHECK(derive_seed(1, 2, 0) != derive_seed(2, 2, 0));
}
