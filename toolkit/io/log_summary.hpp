#pragma once
// Counts and ranges of a log or a map, as `tagalong info` prints them.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/log.hpp"
#include "core/occupancy_grid.hpp"
#include "io/log_reader.hpp"

namespace tagalong::io {

struct LogSummary {
  std::string format, path;
  std::string source_format;  // HDF5 logs: the format they were converted from
  std::size_t scans = 0, odometry = 0, images = 0, legs = 0, truth = 0;
  std::size_t beams_min = 0, beams_max = 0;  // equal when every scan has the same count
  double stamp_first_s = 0, stamp_last_s = 0, stamp_min_s = 0, stamp_max_s = 0;
  std::size_t non_monotonic_stamps = 0, invalid_beams = 0, total_beams = 0;
  bool has_reference = false, has_scan_odometry = false, has_camera_model = false;
  std::vector<std::string> warnings;
};

// Walks the log frame by frame (HDF5 logs are not loaded whole).
LogSummary summarize_log(const std::string& path, const LogReadOptions& opt = {});
LogSummary summarize_log(const Log& log);
nlohmann::ordered_json to_json(const LogSummary& s);

struct MapSummary {
  std::string format, path;
  int width = 0, height = 0;
  double resolution_m = 0, origin_x_m = 0, origin_y_m = 0;
  std::size_t free = 0, occupied = 0, unknown = 0;
};
MapSummary summarize_map(const std::string& path);
MapSummary summarize_map(const OccupancyGrid& grid);
nlohmann::ordered_json to_json(const MapSummary& s);

// True when `path` names a map file by its extension (.map .yaml .yml .pgm .png).
bool is_map_path(const std::string& path);

}  // namespace tagalong::io
