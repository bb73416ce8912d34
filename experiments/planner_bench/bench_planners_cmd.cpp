// `tagalong bench-planners`: the Laplace planner against grid A* and OMPL's
// sampling planners on MovingAI maps and map_server maps (issue 7, item 6).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/command.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/rng.hpp"
#include "experiments/planner_bench/grid_benchmark.hpp"
#include "experiments/planner_bench/path_picture.hpp"
#include "io/map_io.hpp"
#include "planning/free_space.hpp"
#include "planning/grid_astar.hpp"
#include "planning/laplace_planner.hpp"

namespace tagalong {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string maps, scen, out, config;
  int per_map = 5;
  int maps_per_set = 1;
  double time_limit_s = 1.0;
  double motion_step_cells = 0.25;
  double robot_radius_m = 0.25;  // for metric (map_server) maps; MovingAI maps use 0
  std::uint64_t seed = 1;
  bool json = false;
};

struct MapEntry {
  std::string set, name, path;
};

std::vector<MapEntry> find_maps(const Options& o) {
  if (!fs::is_directory(o.maps)) throw InputError(o.maps, "--maps", "not a folder");
  std::map<std::string, std::vector<MapEntry>> by_set;
  for (const auto& e : fs::recursive_directory_iterator(o.maps)) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".map" && ext != ".yaml")) continue;
    MapEntry m;
    m.path = e.path().string();
    m.name = e.path().stem().string();
    m.set = e.path().parent_path() == fs::path(o.maps) ? "maps" : e.path().parent_path().filename().string();
    by_set[m.set].push_back(m);
  }
  std::vector<MapEntry> out;
  for (auto& [set, v] : by_set) {
    std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.path < b.path; });
    for (int i = 0; i < std::min<int>(o.maps_per_set, int(v.size())); ++i) out.push_back(v[i]);
  }
  if (out.empty()) throw InputError(o.maps, "--maps", "no .map or map_server .yaml files below it");
  return out;
}

// Problems for a map: the scenario file's last (longest) K entries, or K
// seeded random pairs of connected cells at least a quarter diagonal apart.
std::vector<std::pair<Eigen::Vector2i, Eigen::Vector2i>> problems_for(const MapEntry& m, const OccupancyGrid& g,
                                                                      const planning::FreeMask& mask,
                                                                      const Options& o) {
  std::vector<std::pair<Eigen::Vector2i, Eigen::Vector2i>> out;
  if (fs::path(m.path).extension() == ".map") {
    std::string scen = m.path + ".scen";
    if (!o.scen.empty()) {
      scen = (fs::path(o.scen) / fs::relative(m.path, o.maps)).string() + ".scen";
      if (!fs::exists(scen)) scen = (fs::path(o.scen) / (fs::path(m.path).filename().string() + ".scen")).string();
    }
    if (!fs::exists(scen)) throw InputError(scen, "", "scenario file not found for " + m.path);
    const auto sc = io::read_movingai_scen(scen);
    for (std::size_t k = sc.size() > std::size_t(o.per_map) ? sc.size() - o.per_map : 0; k < sc.size(); ++k)
      out.emplace_back(io::movingai_cell(sc[k].start_x, sc[k].start_y, g.height),
                       io::movingai_cell(sc[k].goal_x, sc[k].goal_y, g.height));
    return out;
  }
  const std::vector<int> comp = planning::components(mask);
  std::vector<int> count(comp.size() + 1, 0);
  for (int c : comp)
    if (c >= 0) ++count[c];
  const int big = int(std::max_element(count.begin(), count.end()) - count.begin());
  std::vector<int> cells;
  for (std::size_t i = 0; i < comp.size(); ++i)
    if (comp[i] == big) cells.push_back(int(i));
  if (cells.empty()) return out;
  Rng rng(derive_seed(o.seed, std::hash<std::string>{}(m.name)));
  std::uniform_int_distribution<std::size_t> pick(0, cells.size() - 1);
  const double min_sep = 0.25 * std::hypot(g.width, g.height);
  for (int tries = 0; tries < 10000 && int(out.size()) < o.per_map; ++tries) {
    const int a = cells[pick(rng)], b = cells[pick(rng)];
    const Eigen::Vector2i ca(a % g.width, a / g.width), cb(b % g.width, b / g.width);
    if ((ca - cb).cast<double>().norm() >= min_sep) out.emplace_back(ca, cb);
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json num_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

int run(const Options& o) {
  if (o.per_map < 1) throw InputError("", "--per-map", "must be >= 1");
  if (!(o.time_limit_s > 0)) throw InputError("", "--time-limit", "must be > 0");
  const std::vector<MapEntry> maps = find_maps(o);
  fs::create_directories(fs::path(o.out) / "ompl_logs");
  planning::PlanningOptions popts;
  if (!o.config.empty()) popts = planning::PlanningOptions::from_yaml(ConfigReader::load(o.config).child("planning"));

  struct Acc {
    int problems = 0, success = 0;
    std::vector<double> ratio, clearance, time_ms, replan_ms;
  };
  std::map<std::pair<std::string, std::string>, Acc> acc;  // (set, planner)
  std::vector<std::string> sets;
  nlohmann::json settings_all = nlohmann::json::object();
  std::ofstream runs_csv(fs::path(o.out) / "runs.csv");
  runs_csv << "set,map,problem,planner,success,failure,length_m,optimal_m,clearance_m,time_ms,replan_ms\n";
  bool picture_done = false;
  Progress prog("bench-planners", maps.size());
  for (const auto& m : maps) {
    const bool metric = fs::path(m.path).extension() == ".yaml";
    const OccupancyGrid g = io::read_map(m.path);
    BenchSettings bs;
    bs.time_limit_s = o.time_limit_s;
    bs.motion_step_cells = o.motion_step_cells;
    bs.seed = o.seed;
    bs.laplace = popts;
    // MovingAI maps are abstract grids (1 m per cell): the robot is a point.
    bs.laplace.robot_radius_m = metric ? o.robot_radius_m : 0.0;
    const planning::FreeMask mask = planning::inflate(g, bs.laplace.robot_radius_m / g.resolution_m);
    const auto probs = problems_for(m, g, mask, o);
    if (std::find(sets.begin(), sets.end(), m.set) == sets.end()) sets.push_back(m.set);
    for (std::size_t k = 0; k < probs.size(); ++k) {
      BenchProblem p;
      p.set = m.set;
      p.map_name = m.name;
      p.grid = &g;
      p.start = probs[k].first;
      p.goal = probs[k].second;
      const auto a = planning::astar(mask, p.start, p.goal);
      if (!a) continue;  // "where a path exists"
      p.optimal_length_m = a->length_cells * g.resolution_m;
      bs.seed = derive_seed(o.seed, std::hash<std::string>{}(m.name), k);
      nlohmann::json settings;
      const std::string log = (fs::path(o.out) / "ompl_logs" / (m.set + "_" + m.name + "_" + std::to_string(k) + ".log")).string();
      const std::vector<PlannerRun> runs = run_problem(p, bs, log, &settings);
      settings["robot_radius_m"] = bs.laplace.robot_radius_m;
      settings_all[m.set + "/" + m.name] = settings;
      for (const auto& r : runs) {
        Acc& ac = acc[{m.set, r.planner}];
        ++ac.problems;
        ac.time_ms.push_back(r.time_ms);
        if (r.success) {
          ++ac.success;
          ac.ratio.push_back(r.length_m / p.optimal_length_m);
          ac.clearance.push_back(r.clearance_m);
        }
        if (std::isfinite(r.replan_ms)) ac.replan_ms.push_back(r.replan_ms);
        runs_csv << m.set << "," << m.name << "," << k << "," << r.planner << "," << (r.success ? 1 : 0) << ","
                 << r.failure << "," << r.length_m << "," << p.optimal_length_m << "," << r.clearance_m << ","
                 << r.time_ms << "," << (std::isfinite(r.replan_ms) ? std::to_string(r.replan_ms) : "") << "\n";
      }
      if (!picture_done) {
        planning::LaplacePlanner lp(g, bs.laplace);
        lp.plan(g.cell_center(p.start.x(), p.start.y()), g.cell_center(p.goal.x(), p.goal.y()));
        if (lp.has_potential()) {
          write_path_picture(g, lp.potential(), runs, (fs::path(o.out) / "paths.png").string());
          picture_done = true;
        }
      }
    }
    prog.tick();
  }
  prog.finish();

  nlohmann::json rows = nlohmann::json::array();
  std::ofstream csv(fs::path(o.out) / "summary.csv"), md(fs::path(o.out) / "summary.md");
  csv << "planner,set,problems,success,length_ratio_mean,clearance_min_mean,time_ms_median,replan_ms_median\n";
  md << "# bench-planners\n\nMaps: " << o.maps << "; " << o.per_map << " problems per map, " << o.maps_per_set
     << " map(s) per set; time limit " << o.time_limit_s << " s per attempt; seed " << o.seed
     << ". Success: a path that starts at the start, ends within one cell of the goal and never enters a "
        "wall (sampled every 0.02 cell). Length ratio: path length over the 8-connected optimum (A*), "
        "successes only. Clearance in metres (MovingAI: 1 m per cell). OMPL settings: settings.json; "
        "OMPL logs (Planner Arena): ompl_logs/.\n\n"
     << "| planner | set | problems | success | length ratio | min clearance | time ms (median) | re-plan ms (median) |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  auto mean = [](const std::vector<double>& v) {
    if (v.empty()) return std::nan("");
    double s = 0;
    for (double x : v) s += x;
    return s / double(v.size());
  };
  for (const auto& set : sets)
    for (const auto& pl : bench_planner_names()) {
      const auto it = acc.find({set, pl});
      if (it == acc.end()) continue;
      const Acc& a = it->second;
      const double succ = a.problems ? double(a.success) / a.problems : 0.0;
      const double lr = mean(a.ratio), cl = mean(a.clearance), tm = median(a.time_ms), rp = median(a.replan_ms);
      nlohmann::json row;
      row["planner"] = pl;
      row["set"] = set;
      row["problems"] = a.problems;
      row["success"] = succ;
      row["length_ratio_mean"] = num_or_null(lr);
      row["clearance_min_mean"] = num_or_null(cl);
      row["time_ms_median"] = num_or_null(tm);
      row["replan_ms_median"] = num_or_null(rp);
      rows.push_back(row);
      auto f = [](double x, int prec) {
        if (!std::isfinite(x)) return std::string("-");
        std::ostringstream s;
        s << std::fixed << std::setprecision(prec) << x;
        return s.str();
      };
      csv << pl << "," << set << "," << a.problems << "," << succ << "," << f(lr, 4) << "," << f(cl, 4) << ","
          << f(tm, 2) << "," << f(rp, 2) << "\n";
      md << "| " << pl << " | " << set << " | " << a.problems << " | " << f(100 * succ, 0) << " % | " << f(lr, 3)
         << " | " << f(cl, 3) << " | " << f(tm, 1) << " | " << f(rp, 1) << " |\n";
    }
  md << "\n![paths](paths.png)\n";
  std::ofstream(fs::path(o.out) / "settings.json") << settings_all.dump(2) << "\n";
  const nlohmann::json summary = {{"rows", rows}};
  std::ofstream(fs::path(o.out) / "summary.json") << summary.dump(2) << "\n";
  if (o.json) std::cout << summary.dump(2) << "\n";
  else std::cout << "wrote " << (fs::path(o.out) / "summary.md").string() << "\n";
  return 0;
}

CommandRegistrar reg{"bench-planners", "Laplace planner vs grid A* and OMPL planners on grid maps",
                     [](CLI::App& sub) {
                       auto o = std::make_shared<Options>();
                       sub.add_option("--maps", o->maps, "Folder of MovingAI .map and/or map_server .yaml maps (searched recursively; set = subfolder)")->required();
                       sub.add_option("--scen", o->scen, "Folder of .map.scen files (default: beside each map)");
                       sub.add_option("--per-map", o->per_map, "Problems per map (the scenario's longest)")->capture_default_str();
                       sub.add_option("--maps-per-set", o->maps_per_set, "Maps per set (first by name)")->capture_default_str();
                       sub.add_option("--time-limit", o->time_limit_s, "Seconds per OMPL attempt")->capture_default_str();
                       sub.add_option("--motion-step", o->motion_step_cells, "OMPL motion-check step, cells")->capture_default_str();
                       sub.add_option("--robot-radius", o->robot_radius_m, "Robot radius on metric maps, m")->capture_default_str();
                       sub.add_option("--config", o->config, "YAML with a planning section");
                       sub.add_option("--seed", o->seed, "Seed")->capture_default_str();
                       sub.add_option("--out", o->out, "Output folder")->required();
                       sub.add_flag("--json", o->json, "Print the summary as JSON");
                       return [o] { return run(*o); };
                     }};

}  // namespace
}  // namespace tagalong
