// Demo stage "plan" (order 50): the return trip of section 5. Plans from the
// far end of the map back to the start over the Laplace potential, drops an
// obstacle the map did not have on the path (as the laser would see it),
// re-solves from the previous potential and plans again.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <queue>

#include "core/error.hpp"
#include "experiments/demo_stage.hpp"
#include "experiments/planner_bench/path_picture.hpp"
#include "io/map_io.hpp"
#include "planning/free_space.hpp"
#include "planning/laplace_planner.hpp"

namespace tagalong {
namespace {

namespace fs = std::filesystem;

// Built-in map: a 12 m x 8 m floor at 5 cm, three rooms off a corridor.
OccupancyGrid corridor_map(bool quick) {
  const double res = quick ? 0.1 : 0.05;
  const int w = int(12.0 / res), h = int(8.0 / res);
  OccupancyGrid g(w, h, res, Cell::Free);
  auto wall = [&](double x0, double y0, double x1, double y1) {
    for (int iy = int(y0 / res); iy < int(std::ceil(y1 / res)); ++iy)
      for (int ix = int(x0 / res); ix < int(std::ceil(x1 / res)); ++ix)
        if (g.in_bounds(ix, iy)) g.at(ix, iy) = Cell::Occupied;
  };
  wall(0, 0, 12, 0.1);
  wall(0, 7.9, 12, 8);
  wall(0, 0, 0.1, 8);
  wall(11.9, 0, 12, 8);
  wall(0, 3.0, 12, 3.1);  // corridor y in [3.1, 4.9]
  wall(0, 4.9, 12, 5.0);
  for (double x : {4.0, 8.0}) wall(x, 0, x + 0.1, 3.0), wall(x, 5.0, x + 0.1, 8);
  for (double x : {1.5, 5.5, 9.5}) {  // doors 1 m wide
    for (int iy = int(3.0 / res); iy < int(3.1 / res) + 1; ++iy)
      for (int ix = int(x / res); ix < int((x + 1.0) / res); ++ix) g.at(ix, iy) = Cell::Free;
    for (int iy = int(4.9 / res); iy < int(5.0 / res) + 1; ++iy)
      for (int ix = int((x + 0.5) / res); ix < int((x + 1.5) / res); ++ix) g.at(ix, iy) = Cell::Free;
  }
  return g;
}

// The free cell nearest `p_m`, and the reachable cell farthest from it (BFS).
std::pair<Eigen::Vector2i, Eigen::Vector2i> pick_goal_and_start(const planning::FreeMask& m, const OccupancyGrid& g,
                                                                  const Eigen::Vector2d& p_m) {
  Eigen::Vector2i goal(-1, -1);
  double best = 1e300;
  for (int iy = 0; iy < m.height; ++iy)
    for (int ix = 0; ix < m.width; ++ix)
      if (m.is_free(ix, iy) && (g.cell_center(ix, iy) - p_m).norm() < best)
        best = (g.cell_center(ix, iy) - p_m).norm(), goal = {ix, iy};
  if (goal.x() < 0) throw InputError("", "map", "no free cell for the return planner");
  std::vector<int> dist(m.free.size(), -1);
  std::queue<int> q;
  dist[goal.y() * m.width + goal.x()] = 0;
  q.push(goal.y() * m.width + goal.x());
  int far = q.front();
  while (!q.empty()) {
    const int i = q.front();
    q.pop();
    far = i;
    const int ix = i % m.width, iy = i / m.width;
    const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (auto& d : nb)
      if (m.is_free(ix + d[0], iy + d[1]) && dist[(iy + d[1]) * m.width + ix + d[0]] < 0) {
        dist[(iy + d[1]) * m.width + ix + d[0]] = dist[i] + 1;
        q.push((iy + d[1]) * m.width + ix + d[0]);
      }
  }
  return {goal, {far % m.width, far / m.width}};
}

void run_plan_stage(DemoContext& ctx) {
  const fs::path dir = fs::path(ctx.out_dir) / "plan";
  fs::create_directories(dir);
  std::string source = "built-in corridor map (12 m x 8 m)";
  OccupancyGrid g;
  Eigen::Vector2d home_m(1.0, 4.0);  // where the outward trip began
  const auto it = ctx.artifacts.find("static_map");
  if (it != ctx.artifacts.end() && fs::exists(it->second)) {
    g = io::read_map(it->second);
    source = it->second;
    home_m = Eigen::Vector2d::Zero();  // SLAM maps start at the origin
  } else {
    g = corridor_map(ctx.quick);
  }
  planning::PlanningOptions opts;  // the paper's defaults (configs/paper.yaml)
  planning::LaplacePlanner planner(g, opts);
  const auto [goal, start] = pick_goal_and_start(planner.mask(), g, home_m);
  const Eigen::Vector2d goal_m = g.cell_center(goal.x(), goal.y()), start_m = g.cell_center(start.x(), start.y());
  const planning::PlanResult r1 = planner.plan(start_m, goal_m);
  if (!r1.ok()) throw RuntimeError("plan stage: " + r1.message);
  // The new obstacle: a 0.4 m box on the path, as the laser would see it on
  // the way back. On a narrow map (the simulated 2 m corridor once walls are
  // inflated by the robot radius) a box on the centre line can close the way
  // entirely, so candidates along and beside the path are tried and the first
  // that leaves start and goal connected is used.
  const int half = std::max(1, int(std::lround(0.2 / g.resolution_m)));
  const auto box_at = [&](const Eigen::Vector2i& c) {
    std::vector<Eigen::Vector2i> cells;
    for (int dy = -half; dy < half; ++dy)
      for (int dx = -half; dx < half; ++dx) cells.emplace_back(c.x() + dx, c.y() + dy);
    return cells;
  };
  const auto leaves_a_way = [&](const std::vector<Eigen::Vector2i>& cells) {
    OccupancyGrid g2 = planner.grid();
    for (const auto& c : cells)
      if (g2.in_bounds(c.x(), c.y())) g2.at(c.x(), c.y()) = Cell::Occupied;
    const planning::FreeMask m2 = planning::inflate(g2, planner.radius_cells());
    const std::vector<int> comp = planning::components(m2);
    if (!m2.is_free(start.x(), start.y()) || !m2.is_free(goal.x(), goal.y())) return false;
    return comp[std::size_t(start.y()) * m2.width + start.x()] == comp[std::size_t(goal.y()) * m2.width + goal.x()];
  };
  std::vector<Eigen::Vector2i> box;
  for (double along : {0.5, 0.4, 0.6, 0.3, 0.7}) {
    const std::size_t k = std::min(r1.path_m.size() - 1, std::size_t(along * double(r1.path_m.size())));
    const std::size_t k2 = std::min(r1.path_m.size() - 1, k + 1);
    Eigen::Vector2d dir = r1.path_m[k2] - r1.path_m[k > 0 ? k - 1 : 0];
    dir = dir.norm() > 1e-9 ? dir.normalized() : Eigen::Vector2d(1, 0);
    const Eigen::Vector2d side(-dir.y(), dir.x());
    for (double off_m : {0.0, 0.25, -0.25, 0.4, -0.4}) {
      const auto cells = box_at(g.cell_of(r1.path_m[k] + off_m * side));
      if (leaves_a_way(cells)) {
        box = cells;
        break;
      }
    }
    if (!box.empty()) break;
  }
  if (box.empty()) {
    *ctx.report << "## Return planning (Laplace potential, section 5)\n\nMap: " << source
                << ": return path of " << r1.length_m << " m; no place for a new obstacle leaves a way "
                << "home on this map, so the re-solve step was skipped.\n\n";
    return;
  }
  const planning::PlanResult r2 = planner.add_obstacles_and_replan(box, start_m);
  if (!r2.ok()) throw RuntimeError("plan stage: after the new obstacle: " + r2.message);

  PlannerRun a, b;
  a.planner = "return path";
  a.success = true;
  a.path_m = r1.path_m;
  b.planner = "after new obstacle";
  b.success = true;
  b.path_m = r2.path_m;
  const std::string png = (dir / "return_path.png").string();
  write_path_picture(planner.grid(), planner.potential(), {a, b}, png);
  ctx.artifacts["return_path_png"] = png;

  std::ostream& rep = *ctx.report;
  rep << std::fixed << std::setprecision(2);
  rep << "## Return planning (Laplace potential, section 5)\n\n"
      << "Map: " << source << ", " << g.width << " x " << g.height << " cells at " << g.resolution_m
      << " m; robot radius " << opts.robot_radius_m << " m. Potential U = -ln psi of the harmonic psi "
      << "(log space, so it never underflows), " << r1.solve.solver << " solve of " << r1.solve.unknowns
      << " cells to residual " << std::scientific << std::setprecision(1) << r1.solve.residual << std::fixed
      << std::setprecision(2) << ".\n\n"
      << "| | length m | min clearance m | potential ms | descent ms |\n|---|---|---|---|---|\n"
      << "| return path | " << r1.length_m << " | " << r1.min_clearance_m << " | " << r1.solve.time_ms << " | "
      << r1.descent_ms << " |\n"
      << "| after a 0.4 m obstacle on the path | " << r2.length_m << " | " << r2.min_clearance_m << " | "
      << r2.solve.time_ms << " (" << r2.solve.solver << (r2.solve.fell_back ? ", fell back to a full solve" : "")
      << ") | " << r2.descent_ms << " |\n\n"
      << "![return path](plan/return_path.png)\n\n";
}

DemoStageRegistrar reg{50, "plan", run_plan_stage};

}  // namespace
}  // namespace tagalong
