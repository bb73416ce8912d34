#include "experiments/planner_bench/grid_benchmark.hpp"

#include <chrono>
#include <cstdlib>
#include <algorithm>
#include <cmath>
#include <map>

#include <ompl/geometric/PathSimplifier.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "core/rng.hpp"
#include "experiments/planner_bench/ompl_laplace_planner.hpp"
#include "planning/free_space.hpp"
#include "planning/grid_astar.hpp"
#include "planning/laplace_planner.hpp"
#include "planning/path_metrics.hpp"

namespace tagalong {

namespace {
// BIT* without its progress properties. ompl::tools::Benchmark samples them
// from a second thread while solve() runs, and BIT*'s read its implicit graph
// while solve() is still building it: OMPL 1.5 segfaults in
// BITstar::ImplicitGraph::numSamples() (seen on MovingAI dao/arena at 1 s).
// The cost is BIT*'s progress curves in Planner Arena; its results stay.
class BitStarWithoutProgress : public ompl::geometric::BITstar {
 public:
  explicit BitStarWithoutProgress(const ompl::base::SpaceInformationPtr& si) : BITstar(si) {
    plannerProgressProperties_.clear();
  }
};
}  // namespace

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;

const std::vector<std::string>& bench_planner_names() {
  static const std::vector<std::string> n = {"laplace", "astar", "rrt", "rrtconnect", "rrtstar",
                                             "informed_rrtstar", "prmstar", "bitstar"};
  return n;
}

namespace {

bool g_ompl_seeded = false;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Judges a final path: it must start at the start, end within one cell of the
// goal and never enter a blocked cell (sampled every 0.02 cell).
void judge(PlannerRun& r, const BenchProblem& p, const planning::ClearanceField& cf) {
  const OccupancyGrid& g = *p.grid;
  std::vector<Eigen::Vector2d> cells;
  for (const auto& q : r.path_m) cells.push_back((q - g.origin_m) / g.resolution_m);
  if (cells.size() < 2) {
    r.success = false;
    if (r.failure.empty()) r.failure = "no path";
    return;
  }
  const Eigen::Vector2d goal(p.goal.x() + 0.5, p.goal.y() + 0.5);
  if ((cells.back() - goal).norm() > 1.0 + 1e-9) {
    r.success = false;
    r.failure = "ends away from the goal";
    return;
  }
  if (cf.collides(cells)) {
    r.success = false;
    r.failure = "enters an obstacle";
    return;
  }
  r.success = true;
  r.length_m = planning::path_length(cells) * g.resolution_m;
  r.clearance_m = cf.min_clearance(cells) * g.resolution_m;
}

}  // namespace

bool seed_ompl(std::uint64_t seed) {
  if (g_ompl_seeded) return false;
  g_ompl_seeded = true;
  // OMPL's seed is 32 bits and must not be 0.
  const std::uint_fast32_t s32 = std::uint_fast32_t((seed ^ (seed >> 32)) & 0xffffffffULL);
  ompl::RNG::setSeed(s32 ? s32 : 1);
  return true;
}

std::vector<PlannerRun> run_problem(const BenchProblem& p, const BenchSettings& s, const std::string& log_path,
                                    nlohmann::json* settings) {
  const OccupancyGrid& g = *p.grid;
  const double res = g.resolution_m;
  const double radius_cells = s.laplace.robot_radius_m / res;
  const planning::FreeMask mask = planning::inflate(g, radius_cells, s.laplace.unknown_is_obstacle);
  // Paths are judged against the map itself (not inflated): entering an
  // inflated cell is allowed, entering a wall is not.
  const planning::ClearanceField raw(planning::inflate(g, 0.0, s.laplace.unknown_is_obstacle));
  auto centre_m = [&](const Eigen::Vector2i& c) { return g.cell_center(c.x(), c.y()); };
  std::map<std::string, PlannerRun> runs;

  {  // A*
    PlannerRun r;
    r.planner = "astar";
    const auto t0 = std::chrono::steady_clock::now();
    const auto a = planning::astar(mask, p.start, p.goal);
    r.time_ms = ms_since(t0);
    if (a)
      for (const auto& c : a->cells) r.path_m.push_back(centre_m(c));
    else
      r.failure = "no path";
    judge(r, p, raw);
    runs["astar"] = r;
  }

  ompl::msg::setLogLevel(std::getenv("TAGALONG_OMPL_LOG") ? ompl::msg::LOG_INFO : ompl::msg::LOG_ERROR);
  // Later problems of a process continue its stream (so a whole run is
  // reproducible); bench-planners gives each map a process of its own.
  seed_ompl(s.seed);
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, g.origin_m.x());
  bounds.setHigh(0, g.origin_m.x() + g.width * res);
  bounds.setLow(1, g.origin_m.y());
  bounds.setHigh(1, g.origin_m.y() + g.height * res);
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  ss.setStateValidityChecker([&mask, &g](const ob::State* st) {
    const auto* v = st->as<ob::RealVectorStateSpace::StateType>();
    const Eigen::Vector2i c = g.cell_of({v->values[0], v->values[1]});
    return mask.is_free(c.x(), c.y());
  });
  // Motions are checked every motion_step_cells (OMPL's resolution is a fraction of
  // the space's extent).
  si->setStateValidityCheckingResolution(s.motion_step_cells * res / space->getMaximumExtent());
  ob::ScopedState<> start(space), goal(space);
  start[0] = centre_m(p.start).x();
  start[1] = centre_m(p.start).y();
  goal[0] = centre_m(p.goal).x();
  goal[1] = centre_m(p.goal).y();
  ss.setStartAndGoalStates(start, goal, 0.5 * res);
  ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  ss.setup();

  const double range_m = (s.range_cells > 0 ? s.range_cells
                                            : std::max(4.0, 0.05 * std::hypot(g.width, g.height))) * res;
  auto rrt = std::make_shared<og::RRT>(si);
  rrt->setRange(range_m);
  auto rrtc = std::make_shared<og::RRTConnect>(si);
  rrtc->setRange(range_m);
  auto rrts = std::make_shared<og::RRTstar>(si);
  rrts->setRange(range_m);
  auto irrts = std::make_shared<og::InformedRRTstar>(si);
  irrts->setRange(range_m);
  auto prms = std::make_shared<og::PRMstar>(si);
  auto bits = std::make_shared<BitStarWithoutProgress>(si);
  const std::map<std::string, std::string> ompl_name = {
      {"laplace", "laplace"}, {"RRT", "rrt"}, {"RRTConnect", "rrtconnect"}, {"RRTstar", "rrtstar"},
      {"InformedRRTstar", "informed_rrtstar"}, {"PRMstar", "prmstar"}, {"BITstar", "bitstar"},
      {"kBITstar", "bitstar"}};  // BIT* renames itself kBITstar when k-nearest (its default)

  auto selected = [&](const std::string& name) {
    return s.planners.empty() || std::find(s.planners.begin(), s.planners.end(), name) != s.planners.end();
  };
  std::vector<ob::PlannerPtr> sampling;
  for (const ob::PlannerPtr& pl : std::vector<ob::PlannerPtr>{rrt, rrtc, rrts, irrts, prms, bits})
    if (selected(ompl_name.at(pl->getName()))) sampling.push_back(pl);
  ot::Benchmark bench(ss, p.set + "/" + p.map_name);
  if (selected("laplace")) bench.addPlanner(make_ompl_laplace_planner(si, g, s.laplace));
  for (const ob::PlannerPtr& pl : sampling) bench.addPlanner(pl);
  if (settings) {
    nlohmann::json js;
    js["range_m"] = range_m;
    js["motion_check_step_m"] = s.motion_step_cells * res;
    js["goal_threshold_m"] = 0.5 * res;
    js["time_limit_s"] = s.time_limit_s;
    js["objective"] = "path length";
    js["simplification"] = "OMPL's PathSimplifier::simplify on the sampling planners' paths, bounded by time_limit_s";
    js["planners"] = nlohmann::json::object();
    for (const ob::PlannerPtr& pl : sampling) {
      std::map<std::string, std::string> params;
      pl->params().getParams(params);
      js["planners"][ompl_name.at(pl->getName())] = params;
    }
    *settings = js;
  }
  Rng rng(derive_seed(s.seed, name_key(p.map_name), std::uint64_t(p.start.x()) * 100003 + p.start.y()));
  bench.setPostRunEvent([&](const ob::PlannerPtr& planner, ot::Benchmark::RunProperties& props) {
    PlannerRun r;
    const auto it = ompl_name.find(planner->getName());
    r.planner = it == ompl_name.end() ? planner->getName() : it->second;
    r.time_ms = 1000.0 * std::atof(props["time REAL"].c_str());
    const auto pdef = planner->getProblemDefinition();
    std::vector<Eigen::Vector2d> lpath;
    planning::LaplacePlanner* lap = ompl_laplace_last(*planner, &lpath);
    if (r.planner == "laplace") {
      // Judged on its own path: the simplifier is for the sampling planners.
      r.path_m = lpath;
      if (lpath.empty()) r.failure = "no solution";
      if (lap && lap->has_potential() && lap->last_solve().fell_back && !lap->last_solve().fallback_reason.empty())
        r.note = lap->last_solve().solver + " solve, after: " + lap->last_solve().fallback_reason;
    } else if (pdef && pdef->hasExactSolution()) {
      const auto path = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
      if (path) {
        // Bounded by the run's time limit: the Benchmark's own simplify step
        // is simplifyMax, unbounded, and took minutes on a long maze path.
        const auto t0 = std::chrono::steady_clock::now();
        og::PathSimplifier(si).simplify(*path, s.time_limit_s);
        props["simplification time REAL"] =
            std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        props["simplified solution length REAL"] = std::to_string(path->length());
      }
      if (path)
        for (std::size_t k = 0; k < path->getStateCount(); ++k) {
          const auto* v = path->getState(k)->as<ob::RealVectorStateSpace::StateType>();
          r.path_m.emplace_back(v->values[0], v->values[1]);
        }
    } else {
      r.failure = "no exact solution in time";
    }
    judge(r, p, raw);
    props["judged success BOOLEAN"] = r.success ? "1" : "0";
    if (r.success) props["judged clearance REAL"] = std::to_string(r.clearance_m);
    if (r.planner == "laplace" && r.success && lap && r.path_m.size() > 4) {
      // Drop a 3x3-cell obstacle on the path (away from both ends) and re-plan
      // from the start.
      std::uniform_int_distribution<std::size_t> pick(r.path_m.size() / 4, 3 * r.path_m.size() / 4);
      const Eigen::Vector2i c = g.cell_of(r.path_m[pick(rng)]);
      std::vector<Eigen::Vector2i> block;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (Eigen::Vector2i(c.x() + dx, c.y() + dy) != p.goal && Eigen::Vector2i(c.x() + dx, c.y() + dy) != p.start)
            block.emplace_back(c.x() + dx, c.y() + dy);
      const planning::PlanResult rr = lap->add_obstacles_and_replan(block, centre_m(p.start));
      r.replan_ms = rr.solve.time_ms + rr.descent_ms;
      props["replan time REAL"] = std::to_string(r.replan_ms / 1000.0);
      props["replan success BOOLEAN"] = rr.ok() ? "1" : "0";
    }
    runs[r.planner] = r;
  });
  // simplify = false: see the post-run event, which simplifies with a bound.
  ot::Benchmark::Request req(s.time_limit_s, 4096.0, 1, 0.05, false, false, false);
  if (selected("laplace") || !sampling.empty()) {
    bench.benchmark(req);
    bench.saveResultsToFile(log_path.c_str());
  }

  std::vector<PlannerRun> out;
  for (const auto& name : bench_planner_names()) {
    if (!selected(name)) continue;
    auto it = runs.find(name);
    if (it != runs.end()) out.push_back(it->second);
    else {
      PlannerRun r;
      r.planner = name;
      r.failure = "did not run";
      out.push_back(r);
    }
  }
  return out;
}

}  // namespace tagalong
