#include "io/log_summary.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>

#include "io/h5_file.hpp"
#include "io/log_hdf5.hpp"
#include "io/map_io.hpp"

namespace tagalong::io {
namespace {

struct Acc {
  LogSummary s;
  bool first = true;
  double prev = 0;
  void scan(const LaserScan& l) {
    const std::size_t n = l.size();
    if (first) {
      s.beams_min = s.beams_max = n;
      s.stamp_first_s = s.stamp_min_s = s.stamp_max_s = l.stamp_s;
    } else {
      if (l.stamp_s < prev) ++s.non_monotonic_stamps;
    }
    s.beams_min = std::min(s.beams_min, n);
    s.beams_max = std::max(s.beams_max, n);
    s.stamp_min_s = std::min(s.stamp_min_s, l.stamp_s);
    s.stamp_max_s = std::max(s.stamp_max_s, l.stamp_s);
    s.stamp_last_s = l.stamp_s;
    s.total_beams += n;
    s.invalid_beams += n - l.valid_count();
    prev = l.stamp_s;
    first = false;
    ++s.scans;
  }
};

}  // namespace

LogSummary summarize_log(const Log& log) {
  Acc a;
  for (const auto& l : log.scans) a.scan(l);
  a.s.format = log.info.format;
  a.s.path = log.info.source_path;
  a.s.odometry = log.odometry.size();
  a.s.images = log.frames.size();
  a.s.legs = log.legs.size();
  a.s.truth = log.truth.size();
  a.s.has_reference = !log.reference_poses.empty();
  a.s.has_scan_odometry = !log.scan_odometry.empty();
  a.s.has_camera_model = log.camera.has_value();
  a.s.warnings = log.info.warnings;
  return a.s;
}

LogSummary summarize_log(const std::string& path, const LogReadOptions& opt) {
  if (detect_log_format(path) != "hdf5") {
    LogSummary s = summarize_log(read_log(path, opt));
    s.path = path;
    return s;
  }
  auto src = open_log_hdf5(path);
  Acc a;
  LogFrame f;
  while (src->next(f)) {
    a.scan(f.scan);
    a.s.has_reference = a.s.has_reference || f.reference.has_value();
    a.s.truth += f.truth ? 1 : 0;
  }
  a.s.format = "hdf5";
  a.s.path = path;
  a.s.warnings = src->info().warnings;
  a.s.has_camera_model = src->camera().has_value();
  const auto file = h5::File::open(path);
  auto rows = [&](const char* name) { return file.exists(name) ? std::size_t(file.shape(name).at(0)) : std::size_t(0); };
  a.s.odometry = rows("/odom/stamp_s");
  a.s.images = rows("/camera/stamp_s");
  a.s.legs = rows("/legs/stamp_s");
  a.s.has_scan_odometry = file.exists("/scan/odometry");
  a.s.source_format = src->info().format;
  return a.s;
}

nlohmann::ordered_json to_json(const LogSummary& s) {
  nlohmann::ordered_json j;
  j["kind"] = "log";
  j["format"] = s.format;
  j["path"] = s.path;
  if (!s.source_format.empty()) j["source_format"] = s.source_format;
  j["scans"] = s.scans;
  if (s.beams_min == s.beams_max) j["beams"] = s.beams_min;
  else j["beams"] = {{"min", s.beams_min}, {"max", s.beams_max}};
  j["odometry"] = s.odometry;
  j["images"] = s.images;
  j["leg_labels"] = s.legs;
  j["truth"] = s.truth;
  j["reference_poses"] = s.has_reference;
  j["scan_odometry"] = s.has_scan_odometry;
  j["camera_model"] = s.has_camera_model;
  j["stamps"] = {{"first_s", s.stamp_first_s}, {"last_s", s.stamp_last_s}, {"min_s", s.stamp_min_s},
                 {"max_s", s.stamp_max_s}, {"duration_s", s.stamp_max_s - s.stamp_min_s}};
  j["non_monotonic_stamps"] = s.non_monotonic_stamps;
  j["invalid_beams"] = s.invalid_beams;
  j["total_beams"] = s.total_beams;
  j["warnings"] = s.warnings;
  return j;
}

bool is_map_path(const std::string& path) {
  const std::string e = std::filesystem::path(path).extension().string();
  return e == ".map" || e == ".yaml" || e == ".yml" || e == ".pgm" || e == ".png";
}

MapSummary summarize_map(const OccupancyGrid& g) {
  MapSummary s;
  s.width = g.width;
  s.height = g.height;
  s.resolution_m = g.resolution_m;
  s.origin_x_m = g.origin_m.x();
  s.origin_y_m = g.origin_m.y();
  s.free = g.count(Cell::Free);
  s.occupied = g.count(Cell::Occupied);
  s.unknown = g.count(Cell::Unknown);
  return s;
}

MapSummary summarize_map(const std::string& path) {
  MapSummary s = summarize_map(read_map(path));
  s.path = path;
  const std::string e = std::filesystem::path(path).extension().string();
  s.format = e == ".map" ? "movingai" : e == ".png" && !std::filesystem::exists(std::filesystem::path(path).replace_extension(".yaml")) ? "png" : "map_server";
  return s;
}

nlohmann::ordered_json to_json(const MapSummary& s) {
  return {{"kind", "map"},          {"format", s.format},   {"path", s.path},
          {"width", s.width},       {"height", s.height},   {"resolution_m", s.resolution_m},
          {"origin_m", {s.origin_x_m, s.origin_y_m}},       {"free", s.free},
          {"occupied", s.occupied}, {"unknown", s.unknown}};
}

}  // namespace tagalong::io
