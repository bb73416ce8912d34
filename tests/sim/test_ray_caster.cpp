#include <cmath>

#include <doctest/doctest.h>

#include "experiments/sim/ray_caster.hpp"
#include "experiments/sim/world.hpp"

using namespace tagalong;
using namespace tagalong::sim;

namespace {
// 5 m x 5 m free grid at 0.05 m with one wall column covering x in [3.0, 3.05).
OccupancyGrid wall_grid() {
  OccupancyGrid g(100, 100, 0.05, Cell::Free);
  for (int iy = 0; iy < 100; ++iy) g.at(60, iy) = Cell::Occupied;
  return g;
}
}  // namespace

TEST_CASE("grid ray casting hits a wall at its analytic distance") {
  const GridRayCaster rc(wall_grid());
  const GridHit h = rc.cast(1.0, 2.5, 1.0, 0.0, 8.0);
  CHECK(h.hit);
  CHECK(h.x_face);
  CHECK(h.t_m == doctest::Approx(2.0).epsilon(1e-9));
  for (double deg : {-50.0, -20.0, 10.0, 35.0}) {
    const double a = deg * M_PI / 180.0;
    const GridHit g = rc.cast(1.0, 2.5, std::cos(a), std::sin(a), 8.0);
    CHECK(g.t_m == doctest::Approx(2.0 / std::cos(a)).epsilon(1e-9));
  }
  // Away from the wall the ray leaves the grid: no return.
  const GridHit back = rc.cast(1.0, 2.5, -1.0, 0.0, 8.0);
  CHECK_FALSE(back.hit);
  CHECK(back.t_m == 8.0);
  // Max range shorter than the wall.
  CHECK_FALSE(rc.cast(1.0, 2.5, 1.0, 0.0, 1.5).hit);
}

TEST_CASE("ray against a circle and a box matches the analytic intersection") {
  const Circle c{3.0, 0.03, 0.06, 7};
  CHECK(ray_circle(0, 0, 1, 0, c) == doctest::Approx(3.0 - std::sqrt(0.06 * 0.06 - 0.03 * 0.03)));
  CHECK(ray_circle(0, 0, 0, 1, c) < 0);
  CHECK(ray_circle(0, 0, -1, 0, c) < 0);  // behind
  const OrientedBox b{2.0, 0.0, M_PI / 4, 0.5, 0.5, -1};
  // A square turned 45 deg shows its corner: at 2 - 0.5*sqrt(2).
  CHECK(ray_box(0, 0, 1, 0, b) == doctest::Approx(2.0 - 0.5 * std::sqrt(2.0)));
  const OrientedBox a{2.0, 1.0, 0.0, 0.5, 0.25, -1};
  CHECK(ray_box(2.0, -1.0, 0, 1, a) == doctest::Approx(1.75));
  CHECK(ray_box(0, 0, 1, 0, a) < 0);
}

TEST_CASE("a scan sees the nearest of wall and leg, and names the leg's owner") {
  const GridRayCaster rc(wall_grid());
  ScanRays r;
  r.x_m = 1.0;
  r.y_m = 2.5;
  r.theta_rad = 0.0;
  const std::vector<Circle> legs{{2.0, 2.5, 0.06, 3}, {2.0, 2.8, 0.06, 3}};
  std::vector<float> ranges;
  std::vector<std::int16_t> owner;
  cast_scan(rc, r, legs, {}, ranges, owner);
  REQUIRE(ranges.size() == 361);
  CHECK(ranges[180] == doctest::Approx(0.94).epsilon(1e-6));  // straight ahead: the leg
  CHECK(owner[180] == 3);
  // Beam 170 (-5 deg) misses both legs and meets the wall.
  const double a = -5.0 * M_PI / 180.0;
  CHECK(ranges[170] == doctest::Approx(2.0 / std::cos(a)).epsilon(1e-6));
  CHECK(owner[170] == -1);
  // The second leg at bearing atan2(0.3, 1.0).
  const int i2 = int(std::lround((std::atan2(0.3, 1.0) + M_PI / 2) / (M_PI / 360)));
  CHECK(owner[i2] == 3);
  CHECK(ranges[i2] == doctest::Approx(std::hypot(1.0, 0.3) - 0.06).epsilon(2e-3));
  int leg_beams = 0;
  for (auto o : owner) leg_beams += o == 3;
  // Each leg of 0.12 m at ~1 m subtends 0.12 rad, about 14 beams of 0.5 deg.
  CHECK(leg_beams >= 24);
  CHECK(leg_beams <= 30);
}

TEST_CASE("generated corridor has its width between the walls") {
  CorridorSpec spec;
  spec.length_m = 10;
  spec.width_m = 2.0;
  spec.doors.push_back({5.0, 1.0, true, 2.0, 2.0});
  const GridRayCaster rc(make_corridor_grid(spec));
  // Across the corridor at x = 2: walls at y = +-1.
  CHECK(rc.cast(2.0, 0.0, 0, 1, 8).t_m == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(rc.cast(2.0, 0.3, 0, -1, 8).t_m == doctest::Approx(1.3).epsilon(1e-9));
  // Through the doorway into the room: wall thickness 0.2 + room depth 2.
  CHECK(rc.cast(5.0, 0.0, 0, 1, 8).t_m == doctest::Approx(3.2).epsilon(1e-9));
  // Along the corridor to its end wall at x = 10.
  CHECK(rc.cast(2.0, 0.0, 1, 0, 9).t_m == doctest::Approx(8.0).epsilon(1e-9));
}
