// The Laplace planner through OMPL's own interface: SimpleSetup, solve(),
// PathGeometric::check(), and a one-run ompl::tools::Benchmark log.
#include <filesystem>
#include <fstream>

#include <doctest/doctest.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>

#include "experiments/planner_bench/grid_benchmark.hpp"
#include "experiments/planner_bench/ompl_laplace_planner.hpp"
#include "test_support.hpp"

using namespace tagalong;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {
// 0.1 m cells, 4 m x 3 m, a wall at x = 2 m with a gap at the top.
OccupancyGrid wall_map() {
  OccupancyGrid g(40, 30, 0.1, Cell::Free);
  for (int y = 0; y < 24; ++y) g.at(20, y) = Cell::Occupied;
  return g;
}
}  // namespace

TEST_CASE("the Laplace planner solves a made problem through OMPL's SimpleSetup") {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const OccupancyGrid g = wall_map();
  planning::PlanningOptions o;
  o.robot_radius_m = 0.1;
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds b(2);
  b.setLow(0);
  b.setHigh(0, 4.0);
  b.setHigh(1, 3.0);
  space->setBounds(b);
  og::SimpleSetup ss(space);
  ss.setStateValidityChecker([&g](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    const Eigen::Vector2i c = g.cell_of({v->values[0], v->values[1]});
    return g.in_bounds(c.x(), c.y()) && g.at(c.x(), c.y()) == Cell::Free;
  });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(0.01);
  ob::ScopedState<> start(space), goal(space);
  start[0] = 0.55;
  start[1] = 0.55;
  goal[0] = 3.45;
  goal[1] = 0.55;
  ss.setStartAndGoalStates(start, goal, 0.1);
  ss.setPlanner(make_ompl_laplace_planner(ss.getSpaceInformation(), g, o));
  const ob::PlannerStatus st = ss.solve(5.0);
  REQUIRE(st == ob::PlannerStatus::EXACT_SOLUTION);
  og::PathGeometric& path = ss.getSolutionPath();
  CHECK(path.check());  // every state and motion valid by OMPL's own checks
  CHECK(path.length() > 2 * 1.9);  // around the wall's top (y >= 2.4 m), not through it
  const auto* last = path.getState(path.getStateCount() - 1)->as<ob::RealVectorStateSpace::StateType>();
  CHECK(std::hypot(last->values[0] - 3.45, last->values[1] - 0.55) <= 0.1 + 1e-9);
  // A start inside the wall is reported as OMPL's INVALID_START.
  ss.clear();
  start[0] = 2.05;
  ss.setStartAndGoalStates(start, goal, 0.1);
  CHECK(ss.solve(1.0) == ob::PlannerStatus::INVALID_START);
}

TEST_CASE("run_problem benchmarks every planner, judges paths and writes an OMPL log") {
  const OccupancyGrid g = wall_map();
  BenchProblem p;
  p.set = "made";
  p.map_name = "wall";
  p.grid = &g;
  p.start = {5, 5};
  p.goal = {34, 5};
  BenchSettings s;
  s.time_limit_s = 0.2;
  s.laplace.robot_radius_m = 0;
  test::TempDir tmp("omplbench");
  nlohmann::json settings;
  const auto runs = run_problem(p, s, tmp.file("b.log"), &settings);
  REQUIRE(runs.size() == bench_planner_names().size());
  CHECK(runs[0].planner == "laplace");
  CHECK(runs[0].success);
  CHECK(runs[0].clearance_m >= 0.05 - 1e-9);
  CHECK(std::isfinite(runs[0].replan_ms));
  CHECK(runs[1].planner == "astar");
  CHECK(runs[1].success);
  CHECK(runs[0].length_m >= 0.9 * runs[1].length_m);
  CHECK(settings["planners"].contains("rrtconnect"));
  std::ifstream log(tmp.file("b.log"));
  std::string first;
  std::getline(log, first);
  CHECK(first.find("OMPL version") != std::string::npos);
}
