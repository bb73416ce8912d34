// `tagalong map-eval LOG... [--json]`: relative and absolute pose errors of
// dead reckoning, our ICP and PCL's ICP against the logs' reference poses,
// with time per scan pair, all in one run (the mapping benchmark).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/command.hpp"
#include "core/error.hpp"
#include "experiments/mapping/map_eval.hpp"
#include "experiments/mapping/mapping_config.hpp"
#include "experiments/mapping/removal_check.hpp"
#include "experiments/mapping/worst_pairs.hpp"
#include "io/log_reader.hpp"

namespace tagalong {
namespace {

struct MapEvalOptions {
  std::vector<std::string> logs;
  bool json = false;
  std::string config;
  std::size_t max_scans = 0;
  bool no_pcl = false;
  std::size_t worst = 0;
  std::string dump_dir;
  std::string poses_dir;
};

// One row per scan: the reference pose, each method's pose and what our ICP
// said about the pair (for diagnosis: where a trajectory leaves the
// reference).
void write_poses_csv(const std::string& dir, const Log& log, const eval::LogEval& le) {
  std::filesystem::create_directories(dir);
  const std::string path = (std::filesystem::path(dir) / (le.log + "-poses.csv")).string();
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw InputError(path, "", "cannot write");
  std::fprintf(f, "scan,ref_x_m,ref_y_m,ref_theta_rad");
  for (const auto& m : le.methods) std::fprintf(f, ",%s_x_m,%s_y_m,%s_theta_rad", m.name.c_str(), m.name.c_str(), m.name.c_str());
  std::fprintf(f, ",icp_reference_scan,icp_matched,icp_degenerate,icp_fused,icp_inlier_fraction,icp_residual_m,icp_failure,icp_revisited_scan\n");
  for (std::size_t k = 0; k < le.scans; ++k) {
    const Pose2& r = log.reference_poses[k];
    std::fprintf(f, "%zu,%.6f,%.6f,%.7f", k, r.x_m, r.y_m, r.theta_rad);
    for (const auto& m : le.methods)
      std::fprintf(f, ",%.6f,%.6f,%.7f", m.poses[k].x_m, m.poses[k].y_m, m.poses[k].theta_rad);
    const auto* rep = le.methods.size() > 1 && k < le.methods[1].reports.size() ? &le.methods[1].reports[k] : nullptr;
    if (rep)
      std::fprintf(f, ",%zu,%d,%d,%d,%.4f,%.5f,%s,%ld", rep->reference_scan, int(rep->matched), int(rep->degenerate),
                   int(rep->fused), rep->inlier_fraction, rep->residual_m, rep->failure.c_str(), rep->revisited_scan);
    else
      std::fprintf(f, ",,,,,,,,");
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

int run_map_eval(const MapEvalOptions& o) {
  const mapping::MappingOptions opt = load_mapping_options(o.config);
  std::vector<mapping::Matcher> matchers{mapping::Matcher::Odometry, mapping::Matcher::PlIcp};
  if (!o.no_pcl && opt.pcl_icp.available()) matchers.push_back(mapping::Matcher::PclIcp);
  nlohmann::json j;
  j["logs"] = nlohmann::json::array();
  j["failed"] = nlohmann::json::array();  // the logs that could not be evaluated, and why
  int failed = 0, done = 0;
  for (const auto& path : o.logs) {
    eval::LogEval le;
    std::vector<std::pair<std::string, eval::RemovalCheck>> removal;
    try {
      io::LogReadOptions ro;
      ro.max_scans = o.max_scans;
      const Log log = io::read_log(path, ro);
      std::cerr << "[map-eval] " << path << ": " << log.scans.size() << " scans\n";
      le = eval::evaluate_log(log, opt, matchers);
      // Simulated logs know which beam hit which person: the moving-object
      // figure, at the true poses (the removal alone) and on our ICP's map.
      if (!log.truth.empty()) {
        removal.emplace_back("true_poses", eval::check_moving_object_removal(log, opt.grid));
        removal.emplace_back("icp", eval::check_moving_object_removal(log, opt.grid, &le.methods[1].poses));
        if (!removal.front().second.available) removal.clear();
      }
      if (o.worst > 0 || !o.dump_dir.empty())
        eval::report_worst_pairs(log, le.log, le.methods[1], le.methods[0], o.worst ? o.worst : 10, o.dump_dir,
                                 std::cerr, opt);
      if (!o.poses_dir.empty()) write_poses_csv(o.poses_dir, log, le);
    } catch (const std::exception& e) {
      ++failed;
      std::cerr << "map-eval: " << path << ": " << e.what() << " (skipped)\n";
      j["failed"].push_back({{"log", path}, {"error", e.what()}});
      continue;
    }
    ++done;
    nlohmann::json jl;
    jl["log"] = le.log;
    jl["scans"] = le.scans;
    jl["methods"] = nlohmann::json::array();
    if (!o.json) {
      std::printf("\n%s (%zu scans)\n", le.log.c_str(), le.scans);
      std::printf("%-9s | %-27s | %-27s | %7s | %6s | %8s | %s\n", "method", "RPE1 trans m mean/rms",
                  "RPE1 rot deg mean/rms", "RPE10 m", "ATE m", "gross %", "ms/pair  warnings");
    }
    for (const auto& m : le.methods) {
      jl["methods"].push_back({{"name", m.name},
                               {"rpe1_trans_m", m.rpe1.trans_mean_m},
                               {"rpe1_rot_deg", m.rpe1.rot_mean_deg},
                               {"rpe10_trans_m", m.rpe10.trans_mean_m},
                               {"rpe10_rot_deg", m.rpe10.rot_mean_deg},
                               {"ate_m", m.ate_m},
                               {"gross_fraction", m.rpe1.gross_fraction},
                               {"reference_jitter_deg", m.jitter.sigma_deg},
                               {"own_rot_sd_deg", m.jitter.own_sd_deg},
                               {"ms_per_pair", m.ms_per_pair}});
      if (!o.json)
        std::printf("%-9s | %12.4f / %-12.4f | %12.3f / %-12.3f | %7.3f | %6.3f | %8.2f | %7.3f  %zu (degenerate %zu)"
                    "  RPE10 rot %.2f deg, %.1f iterations/pair\n",
                    m.name.c_str(), m.rpe1.trans_mean_m, m.rpe1.trans_rms_m, m.rpe1.rot_mean_deg,
                    m.rpe1.rot_rms_deg, m.rpe10.trans_mean_m, m.ate_m, 100.0 * m.rpe1.gross_fraction,
                    m.ms_per_pair, m.warnings.total(), m.warnings.degenerate, m.rpe10.rot_mean_deg, m.iterations_mean);
    }
    if (!o.json && le.methods.size() > 1) {
      // Whether "rotation <= 1/3 of dead reckoning" can be told on this log:
      // the reference's own jitter puts a floor under every method's RPE1.
      const auto& j = le.methods[1].jitter;
      const double third = le.methods[0].rpe1.rot_mean_deg / 3.0;
      std::printf("reference heading jitter (lag-1 covariance of our ICP's RPE1 rotation errors) %.3f deg: a perfect "
                  "matcher's RPE1 rot mean would be %.3f deg, odometry / 3 = %.3f deg%s; own rotation error sd without it:",
                  j.sigma_deg, j.floor_mean_deg, third, j.floor_mean_deg >= third ? " (below the floor: not measurable)" : "");
      for (std::size_t i = 1; i < le.methods.size(); ++i)
        std::printf(" %s %.3f", le.methods[i].name.c_str(), le.methods[i].jitter.own_sd_deg);
      std::printf(" deg\n");
    }
    if (le.methods.size() > 1 && le.methods[1].fused + le.methods[1].fusion_gated > 0) {
      const auto& m = le.methods[1];
      jl["icp_fusion"] = {{"fused_pairs", m.fused}, {"gated_pairs", m.fusion_gated}, {"slid_pairs", m.fusion_slid}};
      if (!o.json)
        std::printf("icp fused with odometry by information at %zu pairs (%zu outside the gate: the match alone, "
                    "but odometry along the weak direction at %zu that slid along it)\n",
                    m.fused, m.fusion_gated - m.fusion_slid, m.fusion_slid);
    }
    if (le.methods.size() > 1 && le.methods[1].revisits > 0) {
      jl["icp_revisits"] = le.methods[1].revisits;
      if (!o.json)
        std::printf("icp placed %zu keyframes by an old keyframe of the same place (mapping.revisit)\n",
                    le.methods[1].revisits);
    }
    if (!le.icp_gross_evidence.empty()) {
      // The scans' own word on each gross pair: the window of scans around
      // it at the reference's poses, and with the pair's pose or step
      // replaced by ours, counted for beams ending in space the other scans
      // saw through. Where the reference is wrong it is said here; the
      // gross figure above counts those pairs all the same.
      std::size_t ours_wrong = 0;
      std::string line;
      nlohmann::json je = nlohmann::json::array();
      for (const auto& e : le.icp_gross_evidence) {
        ours_wrong += e.estimate_wrong;
        const char* verdict = e.same_pose_as_previous ? "reference wrong: the previous pair's pose"
                              : e.reference_wrong     ? "reference wrong"
                              : e.estimate_wrong      ? "ours wrong"
                                                      : "undecided";
        char buf[200];
        std::snprintf(buf, sizeof buf, "%s%zu: %zu / %zu (%s) %s", line.empty() ? "" : ", ", e.pair, e.reference.conflicts,
                      e.estimate.conflicts, e.estimate_pose_only ? "pose" : "step", verdict);
        line += buf;
        je.push_back({{"pair", e.pair},
                      {"beams", e.reference.beams},
                      {"reference_conflicts", e.reference.conflicts},
                      {"icp_conflicts", e.estimate.conflicts},
                      {"icp_replaces", e.estimate_pose_only ? "pose" : "step"},
                      {"verdict", e.reference_wrong ? "reference_wrong" : e.estimate_wrong ? "icp_wrong" : "undecided"}});
      }
      const auto& c = le.icp_rpe1_reference_consistent;
      jl["icp_gross_pairs_free_space"] = je;
      jl["reference_wrong_pairs"] = le.reference_suspect;
      jl["icp_without_reference_wrong_pairs"] = {{"pairs", c.pairs},
                                                 {"rpe1_trans_m", c.trans_mean_m},
                                                 {"rpe1_rot_deg", c.rot_mean_deg},
                                                 {"gross_fraction", c.gross_fraction}};
      if (!o.json) {
        std::string ks;
        for (const auto k : le.reference_suspect) ks += (ks.empty() ? "" : " ") + std::to_string(k);
        std::printf("icp's %zu gross pairs against the scans within 5 of them (beam ends in space the other scans saw "
                    "free, at the reference's poses / with the pair's pose or step replaced by ours): %s\n"
                    "the reference is wrong at %zu of icp's gross pairs [%s], ours at %zu (all counted in the gross "
                    "figure above)\n",
                    le.icp_gross_evidence.size(), line.c_str(), le.reference_suspect.size(), ks.c_str(), ours_wrong);
      }
    }
    for (const auto& [name, rc] : removal) {
      jl["moving_objects"][name] = {{"person_cells", rc.person_cells},
                                    {"person_occupied", rc.person_occupied},
                                    {"followed_person_occupied", rc.target_occupied},
                                    {"person_occupied_without_removal", rc.person_occupied_raw},
                                    {"person_occupied_next_to_wall", rc.person_occupied_by_wall},
                                    {"wall_cells", rc.wall_cells},
                                    {"wall_present_fraction", rc.wall_fraction()},
                                    {"wall_within_one_cell_fraction", rc.wall_near_fraction()}};
      if (!o.json)
        std::printf("moving objects, map at %-10s: person cells occupied %zu of %zu (%zu of them the followed person, %zu next to a wall cell; "
                    "without removal %zu; target 0), wall cells present %.1f %% (within one cell %.1f %%; target >= 98 %%)\n",
                    name == "icp" ? "our ICP" : "true poses", rc.person_occupied, rc.person_cells,
                    rc.target_occupied, rc.person_occupied_by_wall, rc.person_occupied_raw, 100.0 * rc.wall_fraction(),
                    100.0 * rc.wall_near_fraction());
    }
    if (!o.json && le.methods.size() > 2 && le.methods[1].ms_per_pair > 0)
      std::printf("icp is %.1fx faster than pcl_icp per pair\n", le.methods[2].ms_per_pair / le.methods[1].ms_per_pair);
    j["logs"].push_back(jl);
  }
  if (o.json) std::cout << j.dump(2) << "\n";
  if (done == 0 && failed > 0) throw InputError(o.logs.front(), "", "no log could be evaluated");
  return failed ? 1 : 0;
}

CommandRegistrar reg{"map-eval",
                     "Pose errors of odometry, our ICP and PCL's ICP against reference poses, with time per pair",
                     [](CLI::App& sub) {
                       auto o = std::make_shared<MapEvalOptions>();
                       sub.add_option("logs", o->logs, "Logs with reference poses (corrected CARMEN, HDF5)")
                           ->required();
                       sub.add_flag("--json", o->json, "Print JSON instead of a table");
                       sub.add_option("--config", o->config, "Config file (default: configs/paper.yaml)");
                       sub.add_option("--max-scans", o->max_scans, "Only the first N scans of each log");
                       sub.add_flag("--no-pcl", o->no_pcl, "Skip the PCL baseline");
                       sub.add_option("--worst", o->worst, "List our ICP's N worst consecutive pairs (stderr)");
                       sub.add_option("--dump", o->dump_dir, "Draw the worst pairs as PNGs into this folder");
                       sub.add_option("--poses", o->poses_dir,
                                      "Write each log's reference and estimated poses per scan as CSV into this folder");
                       return [o] { return run_map_eval(*o); };
                     }};

}  // namespace
}  // namespace tagalong
