#include <cmath>
#include <set>

#include <doctest/doctest.h>

#include "experiments/mapping/made_scene.hpp"
#include "mapping/log_odds_map.hpp"

using namespace tagalong;
using namespace tagalong::mapping;

namespace {
LaserScan one_beam(float range_m, float range_max_m = 4.0f) {
  LaserScan s;
  s.angle_min_rad = 0;
  s.angle_increment_rad = 0.01f;
  s.range_min_m = 0.05f;
  s.range_max_m = range_max_m;
  s.ranges_m = {range_m};
  s.sanitize();
  return s;
}
}  // namespace

TEST_CASE("A hand-made beam clears the cells it crosses and marks the one it ends in") {
  OccupancyOptions opt;  // 0.05 m cells
  LogOddsMap m({0, 0}, {3, 2}, opt);
  const Pose2 robot(0.125, 1.025, 0.0);  // centre of cell (2, 20), looking along +x
  CHECK(m.integrate(one_beam(1.0f), robot) == 1);
  const OccupancyGrid g = m.static_map();
  CHECK(g.width == 60);
  CHECK(g.height == 40);
  // End point x = 1.125 lies in cell 22.
  CHECK(g.at(22, 20) == Cell::Occupied);
  for (int ix = 2; ix < 22; ++ix) CHECK(g.at(ix, 20) == Cell::Free);
  CHECK(g.at(23, 20) == Cell::Unknown);
  CHECK(g.at(10, 21) == Cell::Unknown);
  CHECK(g.count(Cell::Occupied) == 1);
  CHECK(g.count(Cell::Free) == 20);

  // Invalid beams change nothing.
  LogOddsMap m2({0, 0}, {3, 2}, opt);
  for (float bad : {NAN, INFINITY, -1.0f, 0.01f}) CHECK(m2.integrate(one_beam(bad), robot) == 0);
  CHECK(m2.static_map().count(Cell::Unknown) == std::size_t(60 * 40));

  // A max-range beam clears its whole length and marks nothing.
  LogOddsMap m3({0, 0}, {3, 2}, opt);
  CHECK(m3.integrate(one_beam(4.0f, 2.0f), robot) == 1);
  const OccupancyGrid g3 = m3.static_map();
  CHECK(g3.count(Cell::Occupied) == 0);
  for (int ix = 2; ix < 42; ++ix) CHECK(g3.at(ix, 20) == Cell::Free);  // 2 m from x = 0.125

  // A cell hit many times and then seen through a few times is still
  // occupied by log-odds but is a moving object, dropped from the static map;
  // one more hit would make it static again.
  LogOddsMap m4({0, 0}, {3, 2}, opt);
  for (int k = 0; k < 8; ++k) m4.integrate(one_beam(1.0f), robot);
  for (int k = 0; k < 2; ++k) m4.integrate(one_beam(2.0f), robot);
  CHECK(m4.see_through(22, 20) == 2);
  CHECK_FALSE(m4.moving(22, 20));
  m4.integrate(one_beam(2.0f), robot);
  CHECK(m4.see_through(22, 20) == 3);
  CHECK(m4.moving(22, 20));
  CHECK(m4.raw_map().at(22, 20) == Cell::Occupied);
  CHECK(m4.static_map().at(22, 20) == Cell::Free);
  CHECK(m4.static_map().at(42, 20) == Cell::Occupied);
  m4.integrate(one_beam(1.0f), robot);
  CHECK_FALSE(m4.moving(22, 20));
}

TEST_CASE("A person walking through a made room leaves no trace in the static map") {
  scene::MadeScene room;
  room.add_room(-5.02, -4.02, 5.02, 4.02);
  room.add_box(-1.01, 2.51, 0.02, 3.02);
  scene::ScanSpec spec;
  spec.range_max_m = 12.0;
  OccupancyOptions opt;
  LogOddsMap with_people({-6, -5}, {6, 5}, opt);
  LogOddsMap free_world({-6, -5}, {6, 5}, opt);
  std::set<std::pair<int, int>> person_cells, wall_cells;
  const int scans = 80;
  const int gone = scans - 6;  // the person leaves shortly before the end
  for (int k = 0; k < scans; ++k) {
    // The robot creeps along x, looking ahead; the person crosses in front of
    // it during the first half, standing still for a while on the way (as a
    // followed person does), and leaves through the right-hand side.
    const Pose2 robot(-3.0 + 0.05 * k, -0.5, 0.0);
    scene::MadeScene s = room;
    if (k < gone) {
      const int kw = std::min(k, 10);  // walks in, then stands until it leaves
      const Eigen::Vector2d p(1.5 + 0.03 * kw, -3.5 + 0.28 * kw);
      s.people.push_back({p, 0.2});
      const double r = 0.2;
      for (double dx = -r; dx <= r; dx += 0.01)
        for (double dy = -r; dy <= r; dy += 0.01)
          if (dx * dx + dy * dy <= r * r) {
            const auto c = with_people.cell_of(p + Eigen::Vector2d(dx, dy));
            person_cells.insert({c.x(), c.y()});
          }
    }
    with_people.integrate(scene::cast_scan(s, robot, spec), robot);
    const LaserScan clean = scene::cast_scan(room, robot, spec);
    free_world.integrate(clean, robot);
    for (std::size_t i = 0; i < clean.size(); ++i)
      if (clean.is_valid(i)) {
        const auto c = with_people.cell_of(robot * clean.point(i));
        wall_cells.insert({c.x(), c.y()});
      }
  }
  const OccupancyGrid stat = with_people.static_map();
  const OccupancyGrid raw = with_people.raw_map();
  int person_static = 0, person_raw = 0;
  for (const auto& c : person_cells) {
    if (wall_cells.count(c)) continue;
    person_static += stat.at(c.first, c.second) == Cell::Occupied;
    person_raw += raw.at(c.first, c.second) == Cell::Occupied;
  }
  CHECK(person_static == 0);
  // Without the removal the person would be there: the test can fail.
  CHECK(person_raw > 5);
  std::size_t walls_present = 0, walls_raw = 0;
  for (const auto& c : wall_cells) {
    walls_present += stat.at(c.first, c.second) == Cell::Occupied;
    walls_raw += raw.at(c.first, c.second) == Cell::Occupied;
  }
  MESSAGE("wall cells " << wall_cells.size() << ", present " << walls_present << " (raw " << walls_raw << "); person cells occupied raw "
                        << person_raw << ", static " << person_static << "; moving cells "
                        << with_people.moving_cells());
  REQUIRE(wall_cells.size() > 200);
  CHECK(double(walls_present) >= 0.98 * double(wall_cells.size()));
}

TEST_CASE("Something standing in open space is not marked until it stays; a wall cell is marked at once") {
  OccupancyOptions opt;  // 0.05 m cells, open space below -1.2 log-odds, 10 scans to stay
  LogOddsMap m({0, 0}, {3, 2}, opt);
  // Rows 19-21 seen through up to x = 2.1 m five times: open space.
  auto clear_rows = [&](LogOddsMap& g, int times) {
    for (int k = 0; k < times; ++k)
      for (double y : {0.975, 1.025, 1.075}) g.integrate(one_beam(2.0f), Pose2(0.125, y, 0.0));
  };
  clear_rows(m, 5);
  const Pose2 robot(0.125, 1.025, 0.0);
  // A person steps into cell (22, 20): the beam ends there but marks nothing.
  m.integrate(one_beam(1.0f), robot);
  CHECK(m.appeared_beams() == 1);
  CHECK(m.static_map().at(22, 20) != Cell::Occupied);
  CHECK(m.raw_map().at(22, 20) != Cell::Occupied);
  // It walks on (seen through), comes back for 8 scans: still not marked.
  m.integrate(one_beam(2.0f), robot);
  for (int k = 0; k < 8; ++k) m.integrate(one_beam(1.0f), robot);
  CHECK(m.static_map().at(22, 20) != Cell::Occupied);
  const float open_l = m.log_odds(22, 20);
  CHECK(open_l <= -1.2f);
  // Staying 10 scans in a row it is a new obstacle and is marked (log-odds
  // rises by a hit), and after two more hits it is occupied.
  for (int k = 0; k < 2; ++k) m.integrate(one_beam(1.0f), robot);
  CHECK(m.log_odds(22, 20) == doctest::Approx(open_l + opt.log_odds_hit));
  CHECK(m.static_map().at(22, 20) != Cell::Occupied);
  for (int k = 0; k < 2; ++k) m.integrate(one_beam(1.0f), robot);
  CHECK(m.static_map().at(22, 20) == Cell::Occupied);

  // The same beam into unseen space (a wall, first seen) is marked at once.
  LogOddsMap w({0, 0}, {3, 2}, opt);
  w.integrate(one_beam(1.0f), robot);
  CHECK(w.static_map().at(22, 20) == Cell::Occupied);
  CHECK(w.appeared_beams() == 0);
  // Off: the open-space test is skipped.
  OccupancyOptions off = opt;
  off.appear_free_log_odds = 0;
  LogOddsMap o({0, 0}, {3, 2}, off);
  clear_rows(o, 5);
  const float before = o.log_odds(22, 20);
  o.integrate(one_beam(1.0f), robot);
  CHECK(o.log_odds(22, 20) == doctest::Approx(before + opt.log_odds_hit));
  CHECK(o.appeared_beams() == 0);
}

TEST_CASE("A beam grazing the wall it ends on does not clear the wall's cells before its hit") {
  // Three beams from the origin, 0.5 deg apart about 14.2 deg, ending on the
  // wall y = 1.01 (x = 4.02 for the middle one; neighbouring hits 0.15 m
  // apart). The middle beam runs within half a cell (2.5 cm) of the wall
  // for the last 0.025 / sin(14.2 deg) = 0.102 m before its hit.
  const double deg = M_PI / 180.0, wall_y = 1.01, mid = std::atan2(wall_y, 4.02);
  LaserScan s;
  s.angle_min_rad = float(mid - 0.5 * deg);
  s.angle_increment_rad = float(0.5 * deg);
  s.range_min_m = 0.05f;
  s.range_max_m = 30.0f;
  for (int i = 0; i < 3; ++i) s.ranges_m.push_back(float(wall_y / std::sin(mid + (i - 1) * 0.5 * deg)));
  s.sanitize();
  const Eigen::Vector2d dir(std::cos(mid), std::sin(mid)), hit = dir * std::hypot(4.02, wall_y);
  for (const double keep : {0.5, 0.0}) {
    OccupancyOptions opt;  // 0.05 m cells
    opt.grazing_keep_cells = keep;
    LogOddsMap m({-1, -1}, {6, 3}, opt);
    m.integrate(s, Pose2());
    // 3 cm before the hit, inside the kept stretch: cell (99, 40), the
    // wall's own row (y 1.00-1.05; the lower beam passes below, in row 39).
    const Eigen::Vector2i c = m.cell_of(hit - 0.03 * dir);
    REQUIRE(c == Eigen::Vector2i(99, 40));
    // 0.3 m before the hit: beyond it, cleared either way.
    const Eigen::Vector2i f = m.cell_of(hit - 0.3 * dir);
    if (keep > 0) CHECK(m.log_odds(c.x(), c.y()) == 0.0f);
    else CHECK(m.log_odds(c.x(), c.y()) < 0.0f);
    CHECK(m.log_odds(f.x(), f.y()) < 0.0f);
    const Eigen::Vector2i h = m.cell_of(hit);
    CHECK(m.log_odds(h.x(), h.y()) > 0.0f);
  }
}

TEST_CASE("A wall in the upper part of its cells keeps them when beams graze it from passing poses") {
  // The wall y = 0.985 lies 3.5 cm above the bottom of its cell row 39
  // (y 0.95-1.00, grid from -1). Seen from a robot driving along x, each
  // scan's hits land in row 39, and its beams to the wall farther on cross
  // row 39 2.5-3.5 cm below the wall before they end: at half a cell kept
  // they clear it, and the wall of the other scans is lost (paper_corridor-1
  // (seed 3): our poses 5 mm off drew the corridor's far wall in the upper
  // part of its cells, 97.0 % of the wall cells left; the true poses moved by
  // 5 mm 97.0 % too). Kept within 3/4 of a cell (3.75 cm) of the surface, a
  // beam clears nothing above y = 0.9475: no cell of row 39.
  const double deg = M_PI / 180.0, wall_y = 0.985;
  LaserScan s;
  s.angle_min_rad = float(6 * deg);
  s.angle_increment_rad = float(0.25 * deg);
  s.range_min_m = 0.05f;
  s.range_max_m = 30.0f;
  for (int i = 0; i <= 56; ++i) s.ranges_m.push_back(float(wall_y / std::sin((6 + 0.25 * i) * deg)));  // 6-20 deg
  s.sanitize();
  for (const double keep : {0.5, 0.75}) {
    OccupancyOptions opt;  // 0.05 m cells
    REQUIRE(opt.grazing_keep_cells == 0.75);
    opt.grazing_keep_cells = keep;
    LogOddsMap m({-1, -1}, {14, 3}, opt);
    std::set<std::pair<int, int>> hit;
    for (int k = 0; k < 20; ++k) {
      const Pose2 p(0.07 * k, 0, 0);
      m.integrate(s, p);
      for (std::size_t i = 0; i < s.size(); ++i) {
        const Eigen::Vector2i c = m.cell_of(p * s.point(i));
        REQUIRE(c.y() == 39);
        hit.insert({c.x(), c.y()});
      }
    }
    const OccupancyGrid g = m.static_map();
    std::size_t lost = 0;
    for (const auto& [x, y] : hit) lost += g.at(x, y) != Cell::Occupied;
    if (keep < 0.75) CHECK(lost > 0);  // the beams clear row 39 where they pass 0.95-0.96 (14 of its 159 cells here)
    else CHECK(lost == 0);
  }
}
