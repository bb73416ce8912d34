#include "experiments/planner_bench/planner_batch.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/rng.hpp"
#include "experiments/planner_bench/grid_benchmark.hpp"
#include "experiments/planner_bench/path_picture.hpp"
#include "io/map_io.hpp"
#include "planning/free_space.hpp"
#include "planning/grid_astar.hpp"
#include "planning/laplace_planner.hpp"

namespace tagalong::planner_batch {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kResultVersion = 1;

// A CSV field in quotes, its own quotes doubled (RFC 4180).
std::string csv_quoted(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

json num_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
double num_or_nan(const json& j) { return j.is_number() ? j.get<double>() : std::nan(""); }

planning::PlanningOptions planning_options(const Options& o) {
  if (o.config.empty()) return {};
  return planning::PlanningOptions::from_yaml(ConfigReader::load(o.config).child("planning"));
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
  Rng rng(derive_seed(o.seed, name_key(m.name)));
  std::uniform_int_distribution<std::size_t> pick(0, cells.size() - 1);
  const double min_sep = 0.25 * std::hypot(g.width, g.height);
  for (int tries = 0; tries < 10000 && int(out.size()) < o.per_map; ++tries) {
    const int a = cells[pick(rng)], b = cells[pick(rng)];
    const Eigen::Vector2i ca(a % g.width, a / g.width), cb(b % g.width, b / g.width);
    if ((ca - cb).cast<double>().norm() >= min_sep) out.emplace_back(ca, cb);
  }
  return out;
}

json header(const Options& o, const MapEntry& m) {
  return {{"version", kResultVersion}, {"options_digest", options_digest(o)}, {"set", m.set}, {"map", m.name},
          {"path", m.path}};
}

// One map, every problem, every selected planner (in the child process).
json run_map(const Options& o, const planning::PlanningOptions& popts, const MapEntry& m, bool draw_picture) {
  // This map's own OMPL stream (see the header).
  seed_ompl(derive_seed(o.seed, name_key(m.set + "/" + m.name)));
  const bool metric = fs::path(m.path).extension() == ".yaml";
  const OccupancyGrid g = io::read_map(m.path);
  BenchSettings bs;
  bs.time_limit_s = o.time_limit_s;
  bs.motion_step_cells = o.motion_step_cells;
  bs.laplace = popts;
  bs.planners = o.planners;
  // MovingAI maps are abstract grids (1 m per cell): the robot is a point.
  bs.laplace.robot_radius_m = metric ? o.robot_radius_m : 0.0;
  const planning::FreeMask mask = planning::inflate(g, bs.laplace.robot_radius_m / g.resolution_m);
  const auto probs = problems_for(m, g, mask, o);
  json r = header(o, m);
  r["problems"] = json::array();
  r["without_path"] = 0;
  fs::create_directories(fs::path(o.out) / "ompl_logs");
  for (std::size_t k = 0; k < probs.size(); ++k) {
    BenchProblem p;
    p.set = m.set;
    p.map_name = m.name;
    p.grid = &g;
    p.start = probs[k].first;
    p.goal = probs[k].second;
    const auto a = planning::astar(mask, p.start, p.goal);
    if (!a) {  // "where a path exists"
      r["without_path"] = r["without_path"].get<int>() + 1;
      continue;
    }
    p.optimal_length_m = a->length_cells * g.resolution_m;
    bs.seed = derive_seed(o.seed, name_key(m.name), k);
    json settings;
    const std::string log =
        (fs::path(o.out) / "ompl_logs" / (m.set + "_" + m.name + "_" + std::to_string(k) + ".log")).string();
    const std::vector<PlannerRun> runs = run_problem(p, bs, log, &settings);
    settings["robot_radius_m"] = bs.laplace.robot_radius_m;
    r["settings"] = settings;
    json pj = {{"problem", k},
               {"start", {p.start.x(), p.start.y()}},
               {"goal", {p.goal.x(), p.goal.y()}},
               {"optimal_m", p.optimal_length_m},
               {"runs", json::array()}};
    for (const auto& run : runs)
      pj["runs"].push_back({{"planner", run.planner},
                            {"success", run.success},
                            {"failure", run.failure},
                            {"note", run.note},
                            {"length_m", run.length_m},
                            {"clearance_m", run.clearance_m},
                            {"time_ms", run.time_ms},
                            {"replan_ms", num_or_null(run.replan_ms)}});
    r["problems"].push_back(pj);
    if (draw_picture) {
      planning::LaplacePlanner lp(g, bs.laplace);
      lp.plan(g.cell_center(p.start.x(), p.start.y()), g.cell_center(p.goal.x(), p.goal.y()));
      if (lp.has_potential()) {
        write_path_picture(g, lp.potential(), runs, (fs::path(o.out) / "paths.png").string());
        draw_picture = false;
      }
    }
  }
  return r;
}

// A finished result of this map with these options, or null.
json read_result(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return nullptr;  // torn or foreign: redone
  }
}

bool finished(const json& r, const std::string& digest) {
  return r.is_object() && r.value("version", 0) == kResultVersion && r.value("options_digest", "") == digest &&
         !r.contains("error") && r.contains("problems");
}

void write_failure(const Options& o, const MapEntry& m, const std::string& why) {
  json r = header(o, m);
  r["error"] = why;
  write_file_atomically(result_path(o, m), r.dump(1) + "\n");
}

// Child process: run the map, write its result (or why it failed), exit
// without the parent's clean-up (its buffers and atexit handlers are the
// parent's).
[[noreturn]] void child_main(const Options& o, const planning::PlanningOptions& popts, const MapEntry& m,
                             bool draw_picture) {
  int code = 0;
  try {
    write_file_atomically(result_path(o, m), run_map(o, popts, m, draw_picture).dump(1) + "\n");
  } catch (const std::exception& e) {
    code = 3;
    try {
      write_failure(o, m, e.what());
    } catch (...) {
      code = 4;
    }
  } catch (...) {
    code = 4;
  }
  std::fflush(nullptr);
  ::_exit(code);
}

}  // namespace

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
    const std::size_t n = o.maps_per_set > 0 ? std::min<std::size_t>(o.maps_per_set, v.size()) : v.size();
    out.insert(out.end(), v.begin(), v.begin() + long(n));
  }
  if (out.empty()) throw InputError(o.maps, "--maps", "no .map or map_server .yaml files below it");
  return out;
}

std::string options_digest(const Options& o) {
  std::ostringstream s;
  s << std::setprecision(17) << "per_map " << o.per_map << "\ntime_limit_s " << o.time_limit_s
    << "\nmotion_step_cells " << o.motion_step_cells << "\nrobot_radius_m " << o.robot_radius_m << "\nseed "
    << o.seed << "\nscen " << o.scen << "\nplanners";
  for (const auto& p : o.planners) s << " " << p;
  // The planning section as the config gives it (after its base: file).
  if (!o.config.empty()) s << "\nplanning " << YAML::Dump(ConfigReader::load(o.config).child("planning").node());
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(name_key(s.str())));
  return buf;
}

std::string result_path(const Options& o, const MapEntry& m) {
  return (fs::path(o.out) / "maps" / (m.set + "__" + m.name + ".json")).string();
}

BatchStats run_batch(const Options& o) {
  if (o.per_map < 1) throw InputError("", "--per-map", "must be >= 1");
  if (o.maps_per_set < 0) throw InputError("", "--maps-per-set", "must be >= 0 (0: every map)");
  if (!(o.time_limit_s > 0)) throw InputError("", "--time-limit", "must be > 0");
  if (!(o.motion_step_cells > 0)) throw InputError("", "--motion-step", "must be > 0");
  if (o.jobs < 1) throw InputError("", "--jobs", "must be >= 1");
  for (const auto& p : o.planners)
    if (std::find(bench_planner_names().begin(), bench_planner_names().end(), p) == bench_planner_names().end()) {
      std::string known;
      for (const auto& n : bench_planner_names()) known += (known.empty() ? "" : ", ") + n;
      throw InputError("", "--planners", "unknown planner '" + p + "' (known: " + known + ")");
    }
  const planning::PlanningOptions popts = planning_options(o);  // a bad config stops here, before any map
  const std::vector<MapEntry> maps = find_maps(o);
  const std::string digest = options_digest(o);
  fs::create_directories(fs::path(o.out) / "maps");
  BatchStats st;
  st.maps = maps.size();
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < maps.size(); ++i) {
    if (finished(read_result(result_path(o, maps[i])), digest)) ++st.skipped;
    else todo.push_back(i);
  }
  Progress progress("bench-planners", todo.size());
  std::map<pid_t, std::size_t> running;  // child -> map
  auto reap_one = [&] {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) throw RuntimeError(std::string("bench-planners: waitpid failed: ") + std::strerror(errno));
    const auto it = running.find(pid);
    if (it == running.end()) return;
    const MapEntry& m = maps[it->second];
    running.erase(it);
    ++st.run;
    if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
      ++st.failed;
      // A child that died without saying why (a signal, a failed write).
      const json r = read_result(result_path(o, m));
      if (!(r.is_object() && r.contains("error") && r.value("options_digest", "") == digest))
        write_failure(o, m,
                      WIFSIGNALED(status) ? "crashed (signal " + std::to_string(WTERMSIG(status)) + ")"
                                          : "exited with code " + std::to_string(WEXITSTATUS(status)));
    }
    progress.tick();
  };
  for (std::size_t i : todo) {
    while (int(running.size()) >= o.jobs) reap_one();
    std::cout.flush();
    std::cerr.flush();
    const pid_t pid = ::fork();
    if (pid < 0) throw RuntimeError(std::string("bench-planners: fork failed: ") + std::strerror(errno));
    if (pid == 0) child_main(o, popts, maps[i], i == 0);
    running[pid] = i;
  }
  while (!running.empty()) reap_one();
  progress.finish();
  return st;
}

json merge(const Options& o) {
  const std::vector<MapEntry> maps = find_maps(o);
  const std::string digest = options_digest(o);
  struct Acc {
    int problems = 0, success = 0;
    std::vector<double> ratio, clearance, time_ms, replan_ms;
  };
  std::map<std::pair<std::string, std::string>, Acc> acc;  // (set, planner)
  std::vector<std::string> sets;
  json settings_all = json::object(), failed = json::array();
  std::ostringstream runs_csv;
  runs_csv << "set,map,problem,planner,success,failure,length_m,optimal_m,clearance_m,time_ms,replan_ms,note\n";
  std::vector<std::string> notes;  // laplace fallbacks, for summary.md
  int without_path = 0;
  for (const auto& m : maps) {
    const json r = read_result(result_path(o, m));
    if (!finished(r, digest)) {
      const std::string why = r.is_object() && r.contains("error") && r["error"].is_string()
                                  ? r["error"].get<std::string>()
                                  : "no result (not run with these options)";
      failed.push_back({{"map", m.set + "/" + m.name}, {"error", why}});
      continue;
    }
    if (std::find(sets.begin(), sets.end(), m.set) == sets.end()) sets.push_back(m.set);
    if (r.contains("settings")) settings_all[m.set + "/" + m.name] = r["settings"];
    without_path += r.value("without_path", 0);
    for (const auto& pj : r["problems"]) {
      const double optimal_m = pj["optimal_m"];
      for (const auto& run : pj["runs"]) {
        const std::string planner = run["planner"];
        const bool ok = run["success"];
        const double len = run["length_m"], cl = run["clearance_m"], tm = run["time_ms"];
        const double rp = num_or_nan(run["replan_ms"]);
        Acc& a = acc[{m.set, planner}];
        ++a.problems;
        a.time_ms.push_back(tm);
        if (ok) {
          ++a.success;
          a.ratio.push_back(len / optimal_m);
          a.clearance.push_back(cl);
        }
        if (std::isfinite(rp)) a.replan_ms.push_back(rp);
        runs_csv << m.set << "," << m.name << "," << pj["problem"].get<int>() << "," << planner << "," << (ok ? 1 : 0)
                 << "," << run["failure"].get<std::string>() << "," << len << "," << optimal_m << "," << cl << ","
                 << tm << "," << (std::isfinite(rp) ? std::to_string(rp) : "") << "," << csv_quoted(run.value("note", ""))
                 << "\n";
        if (!run.value("note", "").empty())
          notes.push_back(m.set + "/" + m.name + " problem " + std::to_string(pj["problem"].get<int>()) + ", " +
                          planner + ": " + run.value("note", ""));
      }
    }
  }

  auto mean = [](const std::vector<double>& v) {
    if (v.empty()) return std::nan("");
    double s = 0;
    for (double x : v) s += x;
    return s / double(v.size());
  };
  auto median = [](std::vector<double> v) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  auto f = [](double x, int prec) {
    if (!std::isfinite(x)) return std::string("-");
    std::ostringstream s;
    s << std::fixed << std::setprecision(prec) << x;
    return s.str();
  };
  json rows = json::array();
  std::ostringstream csv, md;
  csv << "planner,set,problems,success,length_ratio_mean,clearance_min_mean,time_ms_median,replan_ms_median\n";
  md << "# bench-planners\n\nMaps: " << o.maps << "; " << o.per_map << " problems per map, "
     << (o.maps_per_set > 0 ? std::to_string(o.maps_per_set) + " map(s) per set" : std::string("every map"))
     << " (" << maps.size() - failed.size() << " maps"
     << (without_path ? ", " + std::to_string(without_path) + " problems without a path left out" : std::string())
     << "); time limit " << o.time_limit_s << " s per attempt; seed " << o.seed << "; " << o.jobs
     << " map(s) at once (times are measured under that load). Success: a path that starts at the start, ends "
        "within one cell of the goal and never enters a wall (sampled every 0.02 cell). Length ratio: path length "
        "over the 8-connected optimum (A*), successes only. Clearance in metres (MovingAI: 1 m per cell). OMPL "
        "settings: settings.json; OMPL logs (Planner Arena): ompl_logs/; every run: runs.csv.\n\n"
     << "| planner | set | problems | success | length ratio | min clearance | time ms (median) | re-plan ms (median) |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& set : sets)
    for (const auto& pl : bench_planner_names()) {
      const auto it = acc.find({set, pl});
      if (it == acc.end()) continue;
      const Acc& a = it->second;
      const double succ = a.problems ? double(a.success) / a.problems : 0.0;
      const double lr = mean(a.ratio), cl = mean(a.clearance), tm = median(a.time_ms), rp = median(a.replan_ms);
      rows.push_back({{"planner", pl},
                      {"set", set},
                      {"problems", a.problems},
                      {"success", succ},
                      {"length_ratio_mean", num_or_null(lr)},
                      {"clearance_min_mean", num_or_null(cl)},
                      {"time_ms_median", num_or_null(tm)},
                      {"replan_ms_median", num_or_null(rp)}});
      csv << pl << "," << set << "," << a.problems << "," << succ << "," << f(lr, 4) << "," << f(cl, 4) << ","
          << f(tm, 2) << "," << f(rp, 2) << "\n";
      md << "| " << pl << " | " << set << " | " << a.problems << " | " << f(100 * succ, 0) << " % | " << f(lr, 3)
         << " | " << f(cl, 3) << " | " << f(tm, 1) << " | " << f(rp, 1) << " |\n";
    }
  if (!notes.empty()) {
    md << "\n" << notes.size() << " run(s) where the Laplace potential was not solved as configured:\n\n";
    for (const auto& n : notes) md << "- " << n << "\n";
  }
  if (!failed.empty()) {
    md << "\n**" << failed.size() << " map(s) without a result** (left out of the table above):\n\n";
    for (const auto& fj : failed)
      md << "- " << fj["map"].get<std::string>() << ": " << fj["error"].get<std::string>() << "\n";
  }
  if (fs::exists(fs::path(o.out) / "paths.png")) md << "\n![paths](paths.png)\n";
  const json summary = {{"rows", rows}, {"failed", failed}};
  write_file_atomically((fs::path(o.out) / "runs.csv").string(), runs_csv.str());
  write_file_atomically((fs::path(o.out) / "summary.csv").string(), csv.str());
  write_file_atomically((fs::path(o.out) / "summary.md").string(), md.str());
  write_file_atomically((fs::path(o.out) / "settings.json").string(), settings_all.dump(2) + "\n");
  write_file_atomically((fs::path(o.out) / "summary.json").string(), summary.dump(2) + "\n");
  return summary;
}

}  // namespace tagalong::planner_batch
