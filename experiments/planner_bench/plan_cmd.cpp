// `tagalong plan`: the return planner on one map file. Plans from a start to a
// goal (given, or a MovingAI scenario line), writes the path as CSV and a
// picture (potential heat map + path), optionally drops a new round obstacle,
// re-solves from the previous potential and writes the new path too.
//
// Units follow the map: MovingAI .map files (no metric scale) take cells in the
// scenario file's convention (x right, y down from the top row) and are planned
// with robot radius 0, as the benchmark does; map_server .yaml maps take world
// metres and the planning section's robot radius.
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/command.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "experiments/planner_bench/path_picture.hpp"
#include "io/map_io.hpp"
#include "planning/laplace_planner.hpp"

namespace tagalong {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string map, out, scen, config;
  std::vector<double> start, goal, obstacle;
  int index = -1;
  double robot_radius = -1;
  bool json = false;
};

void write_csv(const std::vector<Eigen::Vector2d>& path_m, const std::string& file) {
  std::ofstream f(file);
  if (!f) throw RuntimeError("cannot write " + file);
  f << "x_m,y_m\n" << std::setprecision(9);
  for (const auto& p : path_m) f << p.x() << "," << p.y() << "\n";
  if (!f) throw RuntimeError("cannot write " + file);
}

nlohmann::json result_json(const planning::PlanResult& r) {
  nlohmann::json j = {{"status", planning::to_string(r.status)},
                      {"solver", r.solve.solver},
                      {"solve_ms", r.solve.time_ms},
                      {"residual", r.solve.residual},
                      {"newton_steps", r.solve.iterations},
                      {"unknowns", r.solve.unknowns},
                      {"descent_ms", r.descent_ms}};
  if (!r.solve.fallback_reason.empty()) j["fallback_reason"] = r.solve.fallback_reason;
  if (r.ok()) {
    j["length_m"] = r.length_m;
    j["clearance_min_m"] = r.min_clearance_m;
    j["points"] = r.path_m.size();
  } else {
    j["message"] = r.message;
  }
  return j;
}

int run(const Options& o) {
  const bool movingai = fs::path(o.map).extension() == ".map";
  const OccupancyGrid g = io::read_map(o.map);
  if (g.width == 0 || g.height == 0) throw InputError(o.map, "", "the map is empty");
  planning::PlanningOptions po;
  if (!o.config.empty()) po = planning::PlanningOptions::from_yaml(ConfigReader::load(o.config).child("planning"));
  if (movingai) po.robot_radius_m = 0;
  if (o.robot_radius >= 0) po.robot_radius_m = o.robot_radius;
  if (!std::isfinite(po.robot_radius_m)) throw InputError("", "--robot-radius", "must be finite");

  // Start and goal in world metres (cell centres for MovingAI cells).
  auto from_user = [&](double x, double y, const char* what) -> Eigen::Vector2d {
    if (!std::isfinite(x) || !std::isfinite(y)) throw InputError("", what, "not a finite point");
    if (!movingai) return {x, y};
    // A cell's centre, in double: a coordinate far off the map stays far off
    // (the planner says so) instead of overflowing an int.
    const double cx = std::floor(x) + 0.5, cy = (g.height - 1) - std::floor(y) + 0.5;  // MovingAI's y runs down
    return g.origin_m + Eigen::Vector2d(cx, cy) * g.resolution_m;
  };
  Eigen::Vector2d start_m, goal_m;
  double optimal = -1;
  if (o.index >= 0) {
    const std::string scen = o.scen.empty() ? o.map + ".scen" : o.scen;
    const auto problems = io::read_movingai_scen(scen);
    if (std::size_t(o.index) >= problems.size())
      throw InputError(scen, "--index", "the scenario has " + std::to_string(problems.size()) + " problems");
    const auto& p = problems[std::size_t(o.index)];
    start_m = from_user(p.start_x, p.start_y, "--index");
    goal_m = from_user(p.goal_x, p.goal_y, "--index");
    optimal = p.optimal_length;
  } else {
    if (o.start.size() != 2 || o.goal.size() != 2)
      throw InputError("", "--start/--goal", "give --start X Y and --goal X Y, or --scen/--index");
    start_m = from_user(o.start[0], o.start[1], "--start");
    goal_m = from_user(o.goal[0], o.goal[1], "--goal");
  }

  fs::create_directories(o.out);
  planning::LaplacePlanner planner(g, po);
  const planning::PlanResult r1 = planner.plan(start_m, goal_m);
  nlohmann::json out = {{"map", o.map},
                        {"width", g.width},
                        {"height", g.height},
                        {"resolution_m", g.resolution_m},
                        {"robot_radius_m", po.robot_radius_m},
                        {"start_m", {start_m.x(), start_m.y()}},
                        {"goal_m", {goal_m.x(), goal_m.y()}},
                        {"plan", result_json(r1)}};
  if (optimal >= 0) out["scenario_optimal_length"] = optimal;
  std::vector<PlannerRun> runs;
  if (r1.ok()) {
    write_csv(r1.path_m, (fs::path(o.out) / "path.csv").string());
    PlannerRun a;
    a.planner = "laplace";
    a.success = true;
    a.path_m = r1.path_m;
    runs.push_back(a);
  }
  std::optional<planning::PlanResult> r2;
  if (!o.obstacle.empty() && r1.ok()) {
    if (o.obstacle.size() != 3 || !(o.obstacle[2] >= 0) || !std::isfinite(o.obstacle[2]))
      throw InputError("", "--obstacle", "expected X Y R with R >= 0");
    const Eigen::Vector2d c_m = from_user(o.obstacle[0], o.obstacle[1], "--obstacle");
    const double r_cells = movingai ? o.obstacle[2] : o.obstacle[2] / g.resolution_m;
    const Eigen::Vector2d cc = (c_m - g.origin_m) / g.resolution_m;
    std::vector<Eigen::Vector2i> cells;
    // Only the disc's cells on the map are visited: a radius of 1e9 covers
    // the map, it does not loop over 10^18 cells.
    const int x0 = std::max(0, floor_to_cell(cc.x() - r_cells)), x1 = std::min(g.width - 1, floor_to_cell(cc.x() + r_cells));
    const int y0 = std::max(0, floor_to_cell(cc.y() - r_cells)), y1 = std::min(g.height - 1, floor_to_cell(cc.y() + r_cells));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if ((Eigen::Vector2d(x + 0.5, y + 0.5) - cc).norm() <= r_cells + 1e-9) cells.emplace_back(x, y);
    r2 = planner.add_obstacles_and_replan(cells, start_m);
    out["obstacle"] = {{"centre_m", {c_m.x(), c_m.y()}}, {"cells", cells.size()}};
    out["replan"] = result_json(*r2);
    if (r2->ok()) {
      write_csv(r2->path_m, (fs::path(o.out) / "replan_path.csv").string());
      PlannerRun b;
      b.planner = "after new obstacle";
      b.success = true;
      b.path_m = r2->path_m;
      runs.push_back(b);
    }
  }
  if (planner.has_potential()) write_path_picture(planner.grid(), planner.potential(), runs, (fs::path(o.out) / "plan.png").string());
  std::ofstream(fs::path(o.out) / "plan.json") << out.dump(2) << "\n";

  if (o.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    auto say = [](const char* what, const planning::PlanResult& r) {
      std::cout << what << ": " << planning::to_string(r.status);
      if (r.ok())
        std::cout << std::fixed << std::setprecision(2) << ", length " << r.length_m << " m, min clearance "
                  << r.min_clearance_m << " m";
      else
        std::cout << " (" << r.message << ")";
      std::cout << std::setprecision(1) << "; " << r.solve.solver << " solve " << r.solve.time_ms << " ms ("
                << r.solve.iterations << " Newton steps, residual " << std::scientific << std::setprecision(1)
                << r.solve.residual << std::fixed << "), descent " << r.descent_ms << " ms\n";
    };
    say("plan", r1);
    if (r2) say("re-plan after the new obstacle", *r2);
    if (optimal >= 0) std::cout << "scenario optimal length (8-connected): " << optimal << "\n";
    std::cout << "wrote " << o.out << "/{path.csv" << (r2 && r2->ok() ? ",replan_path.csv" : "") << ",plan.png,plan.json}\n";
  }
  return r1.ok() && (!r2 || r2->ok()) ? 0 : 1;
}

CommandRegistrar reg{
    "plan", "Plan the return on one map (Laplace potential): path CSV, picture, optional new obstacle and re-solve",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("map", o->map, "MovingAI .map or map_server .yaml")->required();
      sub.add_option("--start", o->start, "Start X Y (cells, MovingAI convention, for .map; metres for .yaml)")
          ->expected(2);
      sub.add_option("--goal", o->goal, "Goal X Y (same units)")->expected(2);
      sub.add_option("--scen", o->scen, "MovingAI scenario file (default: MAP.scen)");
      sub.add_option("--index", o->index, "Scenario line (0-based) to plan instead of --start/--goal");
      sub.add_option("--obstacle", o->obstacle, "New obstacle X Y R (same units; R radius) then re-solve")
          ->expected(3);
      sub.add_option("--robot-radius", o->robot_radius, "Robot radius, m (default: 0 for .map, config for .yaml)");
      sub.add_option("--config", o->config, "YAML with a planning section (default: built-in paper defaults)");
      sub.add_option("--out", o->out, "Output folder")->required();
      sub.add_flag("--json", o->json, "Print the result as JSON");
      return [o] { return run(*o); };
    }};

}  // namespace
}  // namespace tagalong
