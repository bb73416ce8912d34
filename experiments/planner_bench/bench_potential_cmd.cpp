// `tagalong bench-potential`: the potential solvers side by side on MovingAI
// maps: the multigrid Newton solve (ours, the planner's default), the
// red-black Gauss-Seidel reference to the same residual, the direct LDL^T
// solve, the plain double-precision SOR baseline (does its descent move?),
// and the warm re-solve after a local obstacle against a full solve.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/command.hpp"
#include "core/error.hpp"
#include "experiments/paths.hpp"
#include "io/map_io.hpp"
#include "planning/gradient_path.hpp"
#include "planning/log_potential.hpp"
#include "planning/plain_potential.hpp"

namespace tagalong {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string maps;
  std::vector<std::string> names = {"rooms/8room_000", "mazes/maze512-1-0", "random/random512-10-0", "dao/brc100d",
                                    "cities/Berlin_0_256"};
  double tol = 1e-6;
  long ref_max_sweeps = 3000;
  int threads = 2;
  bool json = false;
  std::string method = "linear";
};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Process CPU time (all threads), ms: on a shared machine wall time overstates
// a solve's cost, and CPU time above wall shows what threads bought.
double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

// Largest |U_a - U_b| / max(1, U_b) over cells finite in both, and the number
// of cells finite in one only.
struct Diff {
  double worst = 0;
  std::size_t support_mismatch = 0;
};
Diff max_rel_diff(const planning::LogPotential& a, const planning::LogPotential& b) {
  Diff d;
  for (std::size_t i = 0; i < b.u.size(); ++i) {
    if ((a.u[i] == planning::kInf) != (b.u[i] == planning::kInf)) ++d.support_mismatch;
    else if (b.u[i] < planning::kInf) d.worst = std::max(d.worst, std::abs(a.u[i] - b.u[i]) / std::max(1.0, b.u[i]));
  }
  return d;
}

// Largest distance (cells) from a point of one path to the nearest point of
// the other, both ways (the discrete Hausdorff distance); +inf if either is empty.
double path_distance(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  if (a.empty() || b.empty()) return planning::kInf;
  auto one_way = [](const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& q) {
    double worst = 0;
    for (const auto& x : p) {
      double best = planning::kInf;
      for (const auto& y : q) best = std::min(best, (x - y).squaredNorm());
      worst = std::max(worst, best);
    }
    return std::sqrt(worst);
  };
  return std::max(one_way(a, b), one_way(b, a));
}

// The multigrid solve's phases (SolveStats), as a JSON object and as one
// Markdown cell: guess / hierarchy / near field / Newton (steps) / linear (its) / rest.
nlohmann::json phases_json(const planning::SolveStats& s) {
  return {{"guess_ms", s.guess_ms},
          {"setup_ms", s.setup_ms},
          {"near_field_ms", s.near_field_ms},
          {"newton_ms", s.newton_ms},
          {"linear_ms", s.linear_ms},
          {"newton_steps", s.iterations},
          {"linear_rounds", s.linear_rounds},
          {"bicgstab_iterations", s.linear_iterations}};
}
std::string phases_cell(const planning::SolveStats& s) {
  const double rest = s.time_ms - s.guess_ms - s.setup_ms - s.near_field_ms - s.newton_ms - s.linear_ms;
  char buf[192];
  std::snprintf(buf, sizeof buf, "%.1f / %.1f / %.1f / %.1f (%ld) / %.1f (%ld) / %.1f", s.guess_ms, s.setup_ms,
                s.near_field_ms, s.newton_ms, s.iterations, s.linear_ms, s.linear_iterations, rest);
  return buf;
}

int run(const Options& o) {
  // Without --maps the shared data's MovingAI folder is the default; name the
  // folder looked for, so a machine without ../shared/data says what is missing.
  const std::string dir = o.maps.empty() ? (fs::path(default_data_dir()) / "grid" / "movingai").string() : o.maps;
  if (!fs::is_directory(dir))
    throw InputError(dir, "--maps", "MovingAI folder not found (needs ../shared/data/grid/movingai, or pass --maps DIR)");
  // A NaN tolerance would stop every solver at once with whatever it had.
  if (!(o.tol > 0 && o.tol < 1)) throw InputError("", "--tol", "must be in (0, 1)");
  if (o.threads < 1) throw InputError("", "--threads", "must be >= 1");
  if (o.ref_max_sweeps < 1) throw InputError("", "--ref-max-sweeps", "must be >= 1");
  nlohmann::json rows = nlohmann::json::array();
  std::string phase_table;  // printed after the main table
  if (!o.json)
    std::cout << "residual tolerance " << o.tol << "; red-black GS with " << o.threads << " threads, capped at "
              << o.ref_max_sweeps << " sweeps (a capped run prints >= before its speed-up); multigrid with " << o.threads
              << " threads for its F/J evaluation, the rest sequential; direct single-threaded\n\n"
              << "wall ms, then [process CPU ms]\n\n"
              << "| map | unknowns | multigrid ms [CPU] (Newton steps, BiCGStab its) | red-black GS ms [CPU] (sweeps) | speed-up "
                 "vs GS | multigrid, buffers reused ms [CPU] | direct ms | speed-up vs direct | direct residual | max rel. diff MG vs direct (cells reachable "
                 "in one only) | re-solve ms [CPU] (Newton steps, BiCGStab its) | re-solve, Newton first ms [CPU] (Newton steps, BiCGStab its) | re-solve vs full (cells reachable in one only) | re-solve "
                 "path vs full-solve path, cells | plain SOR: U(start), descent | Laplace path |\n"
              << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& name : o.names) {
    const std::string path = (fs::path(dir) / (name + ".map")).string();
    const OccupancyGrid g = io::read_movingai_map(path);
    const auto scen = io::read_movingai_scen(path + ".scen");
    if (scen.empty()) throw InputError(path + ".scen", "", "no problems");
    const auto& pr = scen.back();  // the longest
    const Eigen::Vector2i start = io::movingai_cell(pr.start_x, pr.start_y, g.height);
    const Eigen::Vector2i goal = io::movingai_cell(pr.goal_x, pr.goal_y, g.height);
    const planning::FreeMask mask = planning::inflate(g, 0.0);
    planning::PlanningOptions po;
    po.residual_tol = o.tol;
    po.threads = o.threads;
    po.multigrid_method = o.method == "newton" ? planning::MultigridMethod::Newton : planning::MultigridMethod::Linear;

    planning::SolveStats sm;
    const double c_mg = cpu_ms();
    planning::LogPotential pot = planning::solve_multigrid(mask, goal, po, &sm);
    const double mg_cpu_ms = cpu_ms() - c_mg;
    const planning::Descent d = planning::descend(mask, pot, {start.x() + 0.5, start.y() + 0.5});
    planning::SolveStats sd;
    const planning::LogPotential direct = planning::solve_direct(mask, goal, &sd);
    const Diff diff_direct = max_rel_diff(pot, direct);

    // Reference: red-black Gauss-Seidel in log space to the same residual.
    planning::PlanningOptions ref = po;
    ref.max_sweeps = int(o.ref_max_sweeps);
    planning::SolveStats sr;
    bool ref_converged = true;
    const auto t0 = std::chrono::steady_clock::now();
    const double c_ref = cpu_ms();
    try {
      planning::solve_red_black_sor(mask, goal, ref, &sr);
    } catch (const RuntimeError&) {
      ref_converged = false;
      sr.time_ms = ms_since(t0);
      sr.iterations = o.ref_max_sweeps;
    }
    const double ref_cpu_ms = cpu_ms() - c_ref;
    // Baseline: plain double SOR and its descent.
    const planning::PlainPotential plain = planning::solve_plain_sor(mask, goal, 1e-12, 2000, 1.9);
    const planning::PlainDescent pd = planning::descend_plain(mask, plain, start, goal);

    // Re-solve after a 3x3 obstacle dropped mid-path, against a full solve.
    std::vector<Eigen::Vector2i> block;
    planning::FreeMask m2 = mask;
    if (d.status == planning::DescentStatus::Reached) {
      const Eigen::Vector2d mid = d.points[d.points.size() / 2];
      const Eigen::Vector2i c(int(mid.x()), int(mid.y()));
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector2i q(c.x() + dx, c.y() + dy);
          if (q == goal || q == start || !m2.is_free(q.x(), q.y())) continue;
          m2.free[std::size_t(q.y()) * m2.width + q.x()] = 0;
          block.push_back(q);
        }
    }
    // The same re-solve with Newton steps first (no near field, as before
    // session 9), from a copy of the same potential, second so that any
    // warm-page advantage is its own.
    planning::LogPotential pot_newton_first = pot;
    const double c_rs = cpu_ms();
    const planning::SolveStats sw = planning::resolve_multigrid(m2, block, po, pot);
    const double resolve_cpu_ms = cpu_ms() - c_rs;
    planning::PlanningOptions po_nf = po;
    po_nf.resolve_near_field_residual = 0;
    const double c_nf = cpu_ms();
    const planning::SolveStats snf = planning::resolve_multigrid(m2, block, po_nf, pot_newton_first);
    const double newton_first_cpu_ms = cpu_ms() - c_nf;
    pot_newton_first = planning::LogPotential{};
    const planning::LogPotential full2 = planning::solve_multigrid(m2, goal, po);
    const Diff diff_resolve = max_rel_diff(pot, full2);
    // The path the robot would take: descents on the re-solved and on the
    // fully solved potential, from the same start.
    const Eigen::Vector2d s0(start.x() + 0.5, start.y() + 0.5);
    const planning::Descent d_re = planning::descend(m2, pot, s0), d_full = planning::descend(m2, full2, s0);
    const bool paths_reach = d_re.status == planning::DescentStatus::Reached && d_full.status == planning::DescentStatus::Reached;
    // A 3x3 block in a one-cell corridor cuts the start off: no path in either field.
    const bool start_cut_off = !full2.reachable(start.x(), start.y());
    const double path_gap = path_distance(d_re.points, d_full.points);
    // The first problem solved again into pot, whose buffers were built for
    // it: what a running planner pays for a new goal (the first solve in a
    // process above pays for its fresh pages too, ~3 ns a byte on this VM).
    planning::SolveStats sb;
    const double c_b = cpu_ms();
    planning::solve_multigrid_into(mask, goal, po, pot, &sb);
    const double reused_cpu_ms = cpu_ms() - c_b;
    const double speedup = sr.time_ms / sm.time_ms;
    nlohmann::json row = {{"map", name},
                          {"unknowns", sm.unknowns},
                          {"multigrid_ms", sm.time_ms},
                          {"multigrid_cpu_ms", mg_cpu_ms},
                          {"multigrid_reused_ms", sb.time_ms},
                          {"multigrid_reused_cpu_ms", reused_cpu_ms},
                          {"multigrid_residual", sm.residual},
                          {"multigrid_newton_steps", sm.iterations},
                          {"multigrid_linear_iterations", sm.linear_iterations},
                          {"direct_ms", sd.time_ms},
                          {"direct_residual", sd.residual},
                          {"max_rel_diff_multigrid_direct", diff_direct.worst},
                          {"cells_reachable_in_one_only_multigrid_direct", diff_direct.support_mismatch},
                          {"reference_ms", sr.time_ms},
                          {"reference_cpu_ms", ref_cpu_ms},
                          {"reference_sweeps", sr.iterations},
                          {"reference_converged", ref_converged},
                          {"speedup_vs_reference", speedup},
                          {"speedup_vs_direct", sd.time_ms / sm.time_ms},
                          {"plain_value_at_start", plain.at(start.x(), start.y())},
                          {"plain_descent_steps", pd.steps},
                          {"plain_reached", pd.reached},
                          {"resolve_ms", sw.time_ms},
                          {"resolve_cpu_ms", resolve_cpu_ms},
                          {"resolve_newton_steps", sw.iterations},
                          {"resolve_linear_iterations", sw.linear_iterations},
                          {"resolve_newton_first_ms", snf.time_ms},
                          {"resolve_newton_first_cpu_ms", newton_first_cpu_ms},
                          {"resolve_newton_first_newton_steps", snf.iterations},
                          {"resolve_newton_first_linear_iterations", snf.linear_iterations},
                          {"resolve_residual", sw.residual},
                          {"resolve_max_rel_diff_to_full", diff_resolve.worst},
                          {"resolve_cells_reachable_in_one_only", diff_resolve.support_mismatch},
                          {"resolve_paths_reached", paths_reach},
                          {"resolve_start_cut_off", start_cut_off},
                          {"resolve_path_vs_full_cells", path_gap},
                          {"laplace_reached", d.status == planning::DescentStatus::Reached},
                          {"phases", {{"cold", phases_json(sm)}, {"reused", phases_json(sb)}, {"resolve", phases_json(sw)}}}};
    rows.push_back(row);
    phase_table += "| " + name + " | " + phases_cell(sm) + " | " + phases_cell(sb) + " | " + phases_cell(sw) + " |\n";
    if (o.json) continue;
    std::cout << "| " << name << " | " << sm.unknowns << " | " << std::fixed << std::setprecision(1) << sm.time_ms << " ["
              << mg_cpu_ms << "] (" << sm.iterations << ", " << sm.linear_iterations << ") | " << sr.time_ms << " [" << ref_cpu_ms
              << "] (" << sr.iterations << (ref_converged ? "" : ", NOT converged") << ") | " << (ref_converged ? "" : ">= ")
              << speedup << "x | " << sb.time_ms << " [" << reused_cpu_ms << "] | " << sd.time_ms << " | " << sd.time_ms / sm.time_ms << "x | " << std::scientific
              << std::setprecision(1) << sd.residual << " | " << diff_direct.worst << " (" << diff_direct.support_mismatch << ")"
              << std::fixed << " | " << sw.time_ms << " [" << resolve_cpu_ms << "] (" << sw.iterations << ", " << sw.linear_iterations << ") | " << snf.time_ms << " ["
              << newton_first_cpu_ms << "] (" << snf.iterations << ", " << snf.linear_iterations << ") | "
              << std::scientific << diff_resolve.worst << " (" << diff_resolve.support_mismatch << ") | ";
    if (start_cut_off) std::cout << "start cut off";
    else std::cout << path_gap << (paths_reach ? "" : " (a descent STALLED)");
    std::cout << std::fixed << " | " << std::setprecision(17) << plain.at(start.x(), start.y()) << std::setprecision(1) << ", "
              << pd.steps << (pd.reached ? " (reached)" : " (stalled)") << " | "
              << (d.status == planning::DescentStatus::Reached ? "reached" : "STALLED") << " |\n";
  }
  if (o.json) std::cout << nlohmann::json{{"tolerance", o.tol}, {"threads", o.threads}, {"rows", rows}}.dump(2) << "\n";
  else
    std::cout << "\nWhere the multigrid time went, wall ms: guess / hierarchy set-up / a re-solve's near field (its "
                 "relaxation and the evaluate after it) / Newton steps (steps) / linear form (BiCGStab its, Newton's "
                 "included) / the rest (a re-solve's reachability search; copies)\n\n"
                 "| map | cold | buffers reused | re-solve |\n|---|---|---|---|\n"
              << phase_table;
  return 0;
}

CommandRegistrar reg{"bench-potential", "Potential solvers side by side: multigrid vs red-black GS vs direct vs plain SOR",
                     [](CLI::App& sub) {
                       auto o = std::make_shared<Options>();
                       sub.add_option("--maps", o->maps, "MovingAI folder (default: <data>/grid/movingai)");
                       sub.add_option("--map", o->names, "Maps relative to the folder, without .map")->capture_default_str();
                       sub.add_option("--tol", o->tol, "Residual both solvers stop at")->capture_default_str();
                       sub.add_option("--ref-max-sweeps", o->ref_max_sweeps, "Cap on the reference's sweeps")->capture_default_str();
                       sub.add_option("--threads", o->threads, "OpenMP threads for the reference")->capture_default_str();
                       sub.add_option("--multigrid-method", o->method, "linear (the default) or newton (session 3's)")
                           ->check(CLI::IsMember({"linear", "newton"}))
                           ->capture_default_str();
                       sub.add_flag("--json", o->json, "JSON instead of a Markdown table");
                       return [o] { return run(*o); };
                     }};

}  // namespace
}  // namespace tagalong
