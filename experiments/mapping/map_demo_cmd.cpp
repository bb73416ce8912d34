// Demo stage "map" (order 40): the outward-way map of the simulated run
// (ctx.artifacts["sim_log"]), else of a Radish log from the data folder, else
// of a scene made in code; writes the static map for the planner
// (ctx.artifacts["static_map"]) and a report section.
#include <filesystem>
#include <iostream>

#include "core/error.hpp"
#include "experiments/demo_stage.hpp"
#include "experiments/mapping/made_scene.hpp"
#include "experiments/mapping/map_builder.hpp"
#include "experiments/mapping/mapping_config.hpp"
#include "experiments/mapping/removal_check.hpp"
#include "experiments/mapping/trajectory_eval.hpp"
#include "experiments/paths.hpp"
#include "io/log_hdf5.hpp"
#include "io/log_reader.hpp"

namespace tagalong {
namespace {
namespace fs = std::filesystem;

void run_map_stage(DemoContext& ctx) {
  const mapping::MappingOptions opt = load_mapping_options("");
  Log log;
  std::string source;
  const auto sim = ctx.artifacts.find("sim_log");
  const std::string carmen = data_subdir(ctx.data_dir, "carmen");
  const fs::path intel = carmen.empty() ? fs::path() : fs::path(carmen) / "intel-corrected.log.gz";
  if (sim != ctx.artifacts.end() && fs::exists(sim->second)) {
    log = io::read_log_hdf5(sim->second);
    source = "simulated outward way (" + sim->second + ")";
  } else if (!carmen.empty() && fs::exists(intel)) {
    io::LogReadOptions ro;
    ro.max_scans = ctx.quick ? 200 : 0;
    log = io::read_log(intel.string(), ro);
    source = "Radish log " + intel.string() + (ctx.quick ? " (first 200 scans)" : "");
  } else {
    log = scene::made_outward_log(ctx.quick ? 30 : 40, ctx.seed);
    source = "scene made in code (office room, followed person, passer-by)";
  }
  const std::string out = (fs::path(ctx.out_dir) / "map").string();
  const MapRun run = run_mapping(log, opt, mapping::Matcher::PlIcp, out);
  ctx.artifacts["static_map"] = run.yaml;
  ctx.artifacts["trajectory"] = run.trajectory_csv;

  std::ostream& r = *ctx.report;
  const auto& w = run.trajectory.warnings;
  r << "## Map of the outward way (section 4)\n\n"
    << "Source: " << source << "; " << log.scans.size() << " scans. Odometry corrected by point-to-line ICP ("
    << run.trajectory.ms_per_pair() << " ms CPU per scan pair), log-odds grid at " << opt.grid.resolution_m
    << " m, moving objects removed (" << run.moving_cells << " cells seen occupied and later seen through).\n\n"
    << "Warnings: " << w.total() << " (no odometry " << w.no_odometry << ", odometry jumps " << w.odometry_jumps
    << ", bad scans " << w.bad_scans << ", failed matches " << w.match_failed << "); degenerate matches "
    << w.degenerate << ".\n\n";
  if (log.reference_poses.size() == log.scans.size()) {
    const auto odo = mapping::build_trajectory(log, mapping::Matcher::Odometry, opt);
    const auto e_odo = eval::relative_pose_error(odo.poses, log.reference_poses, 1);
    const auto e_icp = eval::relative_pose_error(run.trajectory.poses, log.reference_poses, 1);
    r << "| consecutive scans vs reference | translation mean m | rotation mean deg | gross % | ATE m |\n"
      << "|---|---|---|---|---|\n"
      << "| dead reckoning | " << e_odo.trans_mean_m << " | " << e_odo.rot_mean_deg << " | "
      << 100 * e_odo.gross_fraction << " | " << eval::absolute_trajectory_error(odo.poses, log.reference_poses)
      << " |\n| ICP | " << e_icp.trans_mean_m << " | " << e_icp.rot_mean_deg << " | "
      << 100 * e_icp.gross_fraction << " | "
      << eval::absolute_trajectory_error(run.trajectory.poses, log.reference_poses) << " |\n\n";
  }
  const eval::RemovalCheck rc = eval::check_moving_object_removal(log, opt.grid);
  if (rc.available)
    r << "Moving-object removal at the true poses: person cells occupied " << rc.person_occupied << " of "
      << rc.person_cells << " (without removal " << rc.person_occupied_raw << "); wall cells present "
      << rc.wall_present << " of " << rc.wall_cells << " (" << 100.0 * rc.wall_fraction() << " %; within one cell "
      << 100.0 * rc.wall_near_fraction() << " %).\n\n";
  r << "![map and trajectory](map/map_trajectory.png)\n\nStatic map: `map/map.yaml` (map_server), "
    << "`map/static_map.png`; trajectory `map/trajectory.csv`.\n\n";
  std::cerr << "[map] " << run.static_map.width << " x " << run.static_map.height << " cells, static map "
            << run.yaml << "\n";
}

DemoStageRegistrar reg{40, "map", run_map_stage};

}  // namespace
}  // namespace tagalong
