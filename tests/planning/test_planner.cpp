#include <cmath>
#include <fstream>
#include <random>

#include <doctest/doctest.h>

#include "core/config.hpp"
#include "io/map_io.hpp"
#include "planning/grid_astar.hpp"
#include "planning/laplace_planner.hpp"
#include "planning/path_metrics.hpp"
#include "test_support.hpp"

using namespace tagalong;
using namespace tagalong::planning;

namespace {
// Four rooms joined by one-cell doors, 1 m per cell.
OccupancyGrid four_rooms() {
  OccupancyGrid g(41, 41, 1.0, Cell::Free);
  for (int i = 0; i < 41; ++i) {
    g.at(i, 0) = g.at(i, 40) = g.at(0, i) = g.at(40, i) = Cell::Occupied;
    g.at(20, i) = g.at(i, 20) = Cell::Occupied;
  }
  g.at(20, 10) = g.at(20, 30) = g.at(10, 20) = Cell::Free;
  return g;
}
Eigen::Vector2d c(int x, int y) { return {x + 0.5, y + 0.5}; }
}  // namespace

TEST_CASE("A* lengths on made maps: open diagonal, detour, no corner cutting") {
  FreeMask m;
  m.width = 10;
  m.height = 10;
  m.free.assign(100, 1);
  auto p = astar(m, {0, 0}, {9, 9});
  REQUIRE(p);
  CHECK(p->length_cells == doctest::Approx(9 * std::sqrt(2.0)));
  CHECK(astar(m, {0, 0}, {9, 3})->length_cells == doctest::Approx(6 + 3 * std::sqrt(2.0)));
  // Two blocked cells touching at a corner: the diagonal between them is closed.
  m.free[1 * 10 + 0] = 0;  // (0,1)
  m.free[0 * 10 + 1] = 0;  // (1,0)
  CHECK_FALSE(astar(m, {0, 0}, {1, 1}));
  m.free[0 * 10 + 1] = 1;
  CHECK(astar(m, {0, 0}, {1, 1})->length_cells == doctest::Approx(2.0));  // around, not through the corner
  // A wall x = 5, y = 0..8: go round its top end.
  for (int y = 0; y < 9; ++y) m.free[y * 10 + 5] = 0;
  const auto q = astar(m, {4, 0}, {6, 0});
  REQUIRE(q);
  // The only way past is (5,9), entered straight from (4,9) and left to (6,9)
  // (the diagonals (4,8)->(5,9) and (5,9)->(6,8) would cut (5,8)'s corner):
  // 9 up + 2 across + 9 down.
  CHECK(q->length_cells == doctest::Approx(20.0));
}

TEST_CASE("Laplace planner on four rooms: reaches the goal, stays clear, never enters a wall") {
  LaplacePlanner pl(four_rooms());
  PlanningOptions o;
  o.robot_radius_m = 0;
  LaplacePlanner planner(four_rooms(), o);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> u(1, 39);
  const ClearanceField cf(planner.mask());
  int tried = 0;
  while (tried < 40) {
    const int x = u(rng), y = u(rng);
    if (!planner.mask().is_free(x, y)) continue;
    ++tried;
    const PlanResult r = planner.plan(c(x, y), c(35, 35));
    REQUIRE_MESSAGE(r.ok(), r.message);
    CHECK((r.path_m.back() - c(35, 35)).norm() <= 1.0);
    CHECK(r.min_clearance_m >= 0.5 - 1e-9);
    std::vector<Eigen::Vector2d> cells(r.path_m.begin(), r.path_m.end());  // 1 m per cell, origin 0
    CHECK_FALSE(cf.collides(cells));
    const auto a = astar(planner.mask(), {x, y}, {35, 35});
    REQUIRE(a);
    CHECK(r.length_m >= a->length_cells * 0.85);  // any-angle may beat the 8-connected optimum a little
    CHECK(r.length_m <= a->length_cells * 2.0 + 2);
  }
}

TEST_CASE("inflation blocks exactly the cells within the radius of a blocked centre, for any radius") {
  // Against the definition, cell by cell: a 37 x 23 map with 3 % random
  // obstacles and unknown cells, radii on and off integer distances (5 and
  // sqrt 13 fall exactly on cell centres), one beyond the map, and NaN.
  OccupancyGrid g(37, 23, 0.05, Cell::Free);
  std::mt19937 rng(5);
  for (auto& cell : g.cells) {
    const unsigned v = rng() % 100;
    cell = v < 3 ? Cell::Occupied : v < 4 ? Cell::Unknown : Cell::Free;
  }
  for (const bool unknown_blocks : {true, false})
    for (const double r : {0.0, 0.7, 1.0, 1.5, 2.2, std::sqrt(13.0), 5.0, 5.0 - 1e-12, 7.3, 1e9}) {
      CAPTURE(r);
      CAPTURE(unknown_blocks);
      const FreeMask m = inflate(g, r, unknown_blocks);
      int wrong = 0;
      for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) {
          bool near = false;
          for (int v = 0; v < g.height && !near; ++v)
            for (int u = 0; u < g.width && !near; ++u) {
              const Cell cu = g.at(u, v);
              const bool blocked = cu == Cell::Occupied || (unknown_blocks && cu == Cell::Unknown);
              near = blocked && double((u - x) * (u - x) + (v - y) * (v - y)) <= r * r + 1e-9;
            }
          wrong += m.is_free(x, y) == near;
        }
      CHECK(wrong == 0);
    }
  // A radius beyond the map blocks it all (and takes no time: the disc of 2e10 cells is never built).
  CHECK(inflate(g, 1e9).count_free() == 0);
  CHECK(inflate(g, std::nan("")).count_free() == inflate(g, 0.0).count_free());
  // No blocked cell at all: nothing to inflate from, whatever the radius.
  const OccupancyGrid open(37, 23, 0.05, Cell::Free);
  CHECK(inflate(open, 1e9).count_free() == 37 * 23);
  // Just below one cell (within the disc test's 1e-9): the four neighbours, as a radius of 1.
  CHECK(inflate(g, 1.0 - 1e-10).free == inflate(g, 1.0).free);
  CHECK(inflate(g, -2.0).free == inflate(g, 0.0).free);  // a negative radius inflates nothing
}

TEST_CASE("robot radius inflates obstacles; re-plan after a new obstacle on the path goes around it") {
  OccupancyGrid g(60, 30, 0.1, Cell::Free);  // 6 m x 3 m
  for (int x = 0; x < 60; ++x) g.at(x, 0) = g.at(x, 29) = Cell::Occupied;
  for (int y = 0; y < 30; ++y) g.at(0, y) = g.at(59, y) = Cell::Occupied;
  PlanningOptions o;
  o.robot_radius_m = 0.2;
  LaplacePlanner planner(g, o);
  CHECK_FALSE(planner.mask().is_free(2, 15));  // within 0.2 m of the left wall
  CHECK(planner.mask().is_free(3, 15));
  const Eigen::Vector2d start(0.55, 1.5), goal(5.45, 1.5);
  const PlanResult r1 = planner.plan(start, goal);
  REQUIRE(r1.ok());
  CHECK(r1.min_clearance_m >= 0.2);
  // Drop a 0.6 m block on the straight line.
  std::vector<Eigen::Vector2i> block;
  for (int y = 12; y < 18; ++y)
    for (int x = 28; x < 32; ++x) block.emplace_back(x, y);
  const PlanResult r2 = planner.add_obstacles_and_replan(block, start);
  REQUIRE_MESSAGE(r2.ok(), r2.message);
  CHECK(r2.solve.solver == "multigrid_warm");
  CHECK(r2.solve.time_ms >= 0);
  CHECK(r2.length_m > r1.length_m);
  const ClearanceField raw(inflate(planner.grid(), 0.0));
  std::vector<Eigen::Vector2d> cells;
  for (const auto& p : r2.path_m) cells.push_back(planner.to_cells(p));
  CHECK_FALSE(raw.collides(cells));
  CHECK(raw.min_clearance(cells) * 0.1 >= 0.2 - 1e-9);
}

TEST_CASE("bad input: start or goal blocked or off the map, no path, empty map, give a clean status") {
  PlanningOptions o;
  o.robot_radius_m = 0;
  LaplacePlanner planner(four_rooms(), o);
  CHECK(planner.plan(c(20, 5), c(35, 35)).status == PlanStatus::StartInvalid);
  CHECK(planner.plan(c(5, 5), c(20, 5)).status == PlanStatus::GoalInvalid);
  CHECK(planner.plan(c(5, 5), c(80, 5)).status == PlanStatus::GoalInvalid);
  CHECK(planner.plan(c(-3, 5), c(35, 35)).status == PlanStatus::StartInvalid);
  CHECK(planner.plan({NAN, 1}, c(35, 35)).status == PlanStatus::StartInvalid);
  // Beyond int's range: off the map, not an overflowed cast.
  CHECK(planner.plan(c(5, 5), {1e300, 1.0}).status == PlanStatus::GoalInvalid);
  CHECK(planner.plan({-1e300, 1.0}, c(35, 35)).status == PlanStatus::StartInvalid);
  CHECK(planner.plan({1.0, 3e9}, c(35, 35)).status == PlanStatus::StartInvalid);
  OccupancyGrid split = four_rooms();
  split.at(20, 10) = split.at(20, 30) = split.at(10, 20) = Cell::Occupied;
  LaplacePlanner p2(split, o);
  const PlanResult r = p2.plan(c(5, 5), c(35, 35));
  CHECK(r.status == PlanStatus::NoPath);
  CHECK_FALSE(r.message.empty());
  CHECK_FALSE(astar(p2.mask(), {5, 5}, {35, 35}));
  LaplacePlanner empty(OccupancyGrid(0, 0, 0.05), o);
  CHECK(empty.plan({0, 0}, {0, 0}).status == PlanStatus::GoalInvalid);
  OccupancyGrid bad(3, 3, 0.05);
  bad.cells.pop_back();
  CHECK_THROWS_AS(LaplacePlanner(bad, o), InputError);
  // A new obstacle on the goal: a clean status too.
  LaplacePlanner p3(four_rooms(), o);
  REQUIRE(p3.plan(c(5, 5), c(35, 35)).ok());
  CHECK(p3.add_obstacles_and_replan({{35, 35}}, c(5, 5)).status == PlanStatus::GoalInvalid);
}

TEST_CASE("planning options: paper.yaml's section equals the defaults; bad values are named") {
  const ConfigReader cfg = ConfigReader::load(std::string(TAGALONG_SOURCE_DIR) + "/configs/paper.yaml");
  const PlanningOptions a = PlanningOptions::from_yaml(cfg.child("planning")), b;
  CHECK(a.robot_radius_m == b.robot_radius_m);
  CHECK(a.residual_tol == b.residual_tol);
  CHECK(a.step_cells == b.step_cells);
  CHECK(int(a.solver) == int(b.solver));
  CHECK(int(a.multigrid_method) == int(b.multigrid_method));
  CHECK(a.linear_switch_residual == b.linear_switch_residual);
  CHECK(a.linear_max_iterations == b.linear_max_iterations);
  CHECK(a.resolve_near_field_residual == b.resolve_near_field_residual);
  CHECK(a.resolve_linear_max_iterations == b.resolve_linear_max_iterations);
  test::TempDir tmp("plancfg");
  std::ofstream(tmp.file("bad4.yaml")) << "planning:\n  resolve_near_field_residual: -0.1\n";
  CHECK_THROWS_AS(PlanningOptions::from_yaml(ConfigReader::load(tmp.file("bad4.yaml")).child("planning")), InputError);
  std::ofstream(tmp.file("bad.yaml")) << "planning:\n  solver: magic\n";
  CHECK_THROWS_AS(PlanningOptions::from_yaml(ConfigReader::load(tmp.file("bad.yaml")).child("planning")), InputError);
  std::ofstream(tmp.file("bad3.yaml")) << "planning:\n  multigrid_method: guess\n";
  CHECK_THROWS_AS(PlanningOptions::from_yaml(ConfigReader::load(tmp.file("bad3.yaml")).child("planning")), InputError);
  std::ofstream(tmp.file("bad2.yaml")) << "planning:\n  colour: red\n";
  CHECK_THROWS_AS(PlanningOptions::from_yaml(ConfigReader::load(tmp.file("bad2.yaml")).child("planning")), InputError);
}

TEST_CASE("A* lengths equal the MovingAI scenarios' optimal_length on real maps") {
  const std::string dir = REQUIRE_SHARED_DATA("grid/movingai");
  for (const char* name : {"rooms/8room_000", "mazes/maze512-1-0", "random/random512-10-0", "dao/brc100d",
                           "cities/Berlin_0_256"}) {
    const std::string base = dir + "/" + name + ".map";
    const OccupancyGrid g = io::read_movingai_map(base);
    const auto scen = io::read_movingai_scen(base + ".scen");
    REQUIRE(scen.size() > 10);
    const FreeMask m = inflate(g, 0.0);
    // A spread of buckets, the longest included.
    for (std::size_t k = 0; k < scen.size(); k += scen.size() / 6) {
      const auto& s = scen[std::min(k, scen.size() - 1)];
      const auto a = astar(m, io::movingai_cell(s.start_x, s.start_y, g.height), io::movingai_cell(s.goal_x, s.goal_y, g.height));
      REQUIRE(a);
      // Scenario files print 3 to 8 decimals.
      CHECK_MESSAGE(std::abs(a->length_cells - s.optimal_length) <= 1e-3, std::string(name));
    }
    const auto& s = scen.back();
    const auto a = astar(m, io::movingai_cell(s.start_x, s.start_y, g.height), io::movingai_cell(s.goal_x, s.goal_y, g.height));
    REQUIRE(a);
    CHECK(std::abs(a->length_cells - s.optimal_length) <= 1e-3);
  }
}

TEST_CASE("a multigrid solve that fails falls back to the direct solve: the same field, the reason kept") {
  const OccupancyGrid g = four_rooms();
  PlanningOptions o;
  o.newton_max_steps = 1;  // too few for any map: the multigrid solve throws
  LaplacePlanner planner(g, o);
  const PlanResult r = planner.plan(c(5, 5), c(35, 35));
  REQUIRE_MESSAGE(r.ok(), r.message);
  CHECK(r.solve.solver == "direct");
  CHECK(r.solve.fell_back);
  CHECK(r.solve.fallback_reason.find("Newton did not reach residual") != std::string::npos);
  CHECK(r.solve.residual <= o.residual_tol);
  // The field is the direct solve's, cell for cell.
  const LogPotential d = solve_direct(planner.mask(), {35, 35});
  double worst = 0;
  for (std::size_t i = 0; i < d.u.size(); ++i)
    if (std::isfinite(d.u[i])) worst = std::max(worst, std::abs(planner.potential().u[i] - d.u[i]));
  CHECK(worst == 0.0);
  // A re-plan whose warm multigrid re-solve fails falls back too.
  const PlanResult r2 = planner.add_obstacles_and_replan({{20, 10}}, c(5, 5));  // closes one door
  REQUIRE_MESSAGE(r2.ok(), r2.message);
  CHECK(r2.solve.fell_back);
  CHECK(r2.solve.residual <= o.residual_tol);
  for (const auto& p : r2.path_m) CHECK((p - c(20, 10)).norm() > 0.5);  // not through the closed door
  // With a solver that is given enough steps, no fallback.
  LaplacePlanner normal(g, PlanningOptions{});
  const PlanResult r3 = normal.plan(c(5, 5), c(35, 35));
  REQUIRE(r3.ok());
  CHECK_FALSE(r3.solve.fell_back);
  CHECK(r3.solve.fallback_reason.empty());
}

TEST_CASE("the MovingAI problems where multigrid Newton failed are planned (cities/Denver_0_256, rooms/32room_007)") {
  // Found by `bench-planners --maps-per-set 0 --per-map 5 --planners laplace,astar`: the 3 of 620 problems
  // where the Laplace planner said "no solution" (Newton diverged or stalled).
  const std::string dir = REQUIRE_SHARED_DATA("grid/movingai");
  for (const auto& [name, from_end] : std::vector<std::pair<std::string, int>>{
           {"cities/Denver_0_256", 5}, {"cities/Denver_0_256", 4}, {"rooms/32room_007", 3}}) {
    const std::string base = dir + "/" + name + ".map";
    const OccupancyGrid g = io::read_movingai_map(base);
    const auto scen = io::read_movingai_scen(base + ".scen");
    const auto& s = scen[scen.size() - std::size_t(from_end)];
    const Eigen::Vector2i a = io::movingai_cell(s.start_x, s.start_y, g.height),
                          b = io::movingai_cell(s.goal_x, s.goal_y, g.height);
    LaplacePlanner planner(g, PlanningOptions{});
    const PlanResult r = planner.plan(c(a.x(), a.y()), c(b.x(), b.y()));
    CHECK_MESSAGE(r.ok(), (name + ": " + r.message));
    CHECK(r.solve.residual <= 1e-6);
    // Since every step after a rejected Newton step is solved accurately, the
    // multigrid solve itself converges here (the fallback is not needed).
    CHECK_MESSAGE(r.solve.solver == "multigrid", (name + ": " + r.solve.fallback_reason));
    CHECK_FALSE(r.solve.fell_back);
    CHECK(r.length_m >= s.optimal_length * 0.9);
  }
}
