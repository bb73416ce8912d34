// `tagalong map LOG --out DIR`: the outward-way map of a log (odometry + ICP,
// moving objects removed) as PNG and map_server .pgm/.yaml, the trajectory as
// CSV, and a picture of map plus trajectory.
#include <CLI/CLI.hpp>
#include <iostream>

#include "core/command.hpp"
#include "core/error.hpp"
#include "experiments/mapping/map_builder.hpp"
#include "experiments/mapping/mapping_config.hpp"
#include "io/log_reader.hpp"

namespace tagalong {
namespace {

struct MapOptions {
  std::string log, out = "map-out", config, matcher = "icp";
  std::size_t max_scans = 0;
};

int run_map(const MapOptions& o) {
  const mapping::MappingOptions opt = load_mapping_options(o.config);
  mapping::Matcher m = mapping::Matcher::PlIcp;
  if (o.matcher == "odometry") m = mapping::Matcher::Odometry;
  else if (o.matcher == "pcl_icp") m = mapping::Matcher::PclIcp;
  else if (o.matcher != "icp") throw InputError("", "--matcher", "expected icp, pcl_icp or odometry");
  io::LogReadOptions ro;
  ro.max_scans = o.max_scans;
  const Log log = io::read_log(o.log, ro);
  if (log.scans.empty()) throw InputError(o.log, "scans", "log has no laser scans");
  const MapRun run = run_mapping(log, opt, m, o.out);
  const auto& w = run.trajectory.warnings;
  std::cout << "scans " << log.scans.size() << ", pairs matched " << run.trajectory.pairs << ", "
            << run.trajectory.ms_per_pair() << " ms per pair (CPU)\n"
            << "warnings " << w.total() << " (no odometry " << w.no_odometry << ", odometry jumps "
            << w.odometry_jumps << ", bad scans " << w.bad_scans << ", failed matches " << w.match_failed
            << "); degenerate matches " << w.degenerate << "\n"
            << "map " << run.static_map.width << " x " << run.static_map.height << " cells at "
            << run.static_map.resolution_m << " m; occupied " << run.static_map.count(Cell::Occupied)
            << " (before moving-object removal " << run.occupied_raw << ")"
            << ", moving-object cells removed " << run.moving_cells << "\n"
            << "wrote " << run.png << ", " << run.yaml << ", " << run.trajectory_csv << ", " << run.picture << "\n";
  for (const auto& msg : run.trajectory.messages) std::cerr << "warning: " << msg << "\n";
  return 0;
}

CommandRegistrar reg{"map", "Map a log: static occupancy grid (moving objects removed) and trajectory",
                     [](CLI::App& sub) {
                       auto o = std::make_shared<MapOptions>();
                       sub.add_option("log", o->log, "Log file (CARMEN, HDF5, ROS bag, DP-SLAM)")->required();
                       sub.add_option("--out", o->out, "Output folder")->capture_default_str();
                       sub.add_option("--config", o->config, "Config file (default: configs/paper.yaml)");
                       sub.add_option("--matcher", o->matcher, "icp, pcl_icp or odometry")->capture_default_str();
                       sub.add_option("--max-scans", o->max_scans, "Only the first N scans");
                       return [o] { return run_map(*o); };
                     }};

}  // namespace
}  // namespace tagalong
