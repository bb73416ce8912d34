#pragma once
// The whole mapping run on one log: trajectory (odometry + ICP), static map
// with moving objects removed, and the files `tagalong map` and the demo
// write (map PNG, map_server .pgm/.yaml, trajectory CSV, map + trajectory
// picture).
#include <string>
#include <vector>

#include "core/log.hpp"
#include "core/occupancy_grid.hpp"
#include "mapping/mapping_options.hpp"
#include "mapping/trajectory_builder.hpp"

namespace tagalong {

struct MapRun {
  mapping::TrajectoryResult trajectory;
  OccupancyGrid static_map;  // cropped to the observed area
  std::size_t moving_cells = 0;
  std::size_t occupied_raw = 0;  // occupied cells before moving-object removal
  std::size_t scans_used = 0;
  // Written files.
  std::string png, yaml, trajectory_csv, picture;
};

// Builds the map; writes the files into out_dir when it is not empty.
MapRun run_mapping(const Log& log, const mapping::MappingOptions& opt, mapping::Matcher matcher,
                   const std::string& out_dir);

// A picture of the map with the trajectory drawn over it (paper Fig. 26).
void write_map_with_trajectory(const OccupancyGrid& g, const std::vector<Pose2>& poses, const std::string& path);

}  // namespace tagalong
