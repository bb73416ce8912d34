// `tagalong info FILE [--json]`: counts and ranges of any log or map.
#include <CLI/CLI.hpp>
#include <iostream>

#include "core/command.hpp"
#include "io/read_options_cli.hpp"
#include "core/error.hpp"
#include "io/log_summary.hpp"

namespace tagalong {
namespace {

struct InfoOptions {
  std::string file;
  bool json = false;
  io::LogReadOptions read;
};

void print_text(const io::LogSummary& s) {
  std::cout << "log " << s.path << "\n  format: " << s.format;
  if (!s.source_format.empty()) std::cout << " (from " << s.source_format << ")";
  std::cout << "\n  scans: " << s.scans << "\n  beams: " << s.beams_min;
  if (s.beams_max != s.beams_min) std::cout << " .. " << s.beams_max;
  std::cout << "\n  odometry: " << s.odometry << (s.has_scan_odometry ? " (and one pose per scan)" : "")
            << "\n  reference poses: " << (s.has_reference ? "yes" : "no") << "\n  images: " << s.images
            << "\n  leg labels: " << s.legs << "\n  truth frames: " << s.truth << "\n  stamps: " << std::fixed
            << s.stamp_min_s << " .. " << s.stamp_max_s << " s (" << s.stamp_max_s - s.stamp_min_s << " s)"
            << std::defaultfloat << "\n  non-monotonic stamps: " << s.non_monotonic_stamps
            << "\n  invalid beams: " << s.invalid_beams << " of " << s.total_beams << "\n";
  for (const auto& w : s.warnings) std::cout << "  warning: " << w << "\n";
}

void print_text(const io::MapSummary& s) {
  std::cout << "map " << s.path << "\n  format: " << s.format << "\n  size: " << s.width << " x " << s.height
            << " cells\n  resolution: " << s.resolution_m << " m\n  origin: " << s.origin_x_m << ", " << s.origin_y_m
            << " m\n  free: " << s.free << "\n  occupied: " << s.occupied << "\n  unknown: " << s.unknown << "\n";
}

int run_info(const InfoOptions& o) {
  if (io::is_map_path(o.file)) {
    const auto s = io::summarize_map(o.file);
    if (o.json) std::cout << io::to_json(s).dump(2) << "\n";
    else print_text(s);
    return 0;
  }
  const auto s = io::summarize_log(o.file, o.read);
  if (o.json) std::cout << io::to_json(s).dump(2) << "\n";
  else print_text(s);
  return 0;
}

const CommandRegistrar reg{"info", "Print counts and ranges of a log (HDF5, CARMEN, DP-SLAM, ROS bag) or a map",
                           [](CLI::App& sub) {
                             auto o = std::make_shared<InfoOptions>();
                             sub.add_option("file", o->file, "log or map file")->required();
                             sub.add_flag("--json", o->json, "print JSON");
                             io::add_read_options(sub, o->read);
                             return [o] { return run_info(*o); };
                           }};

}  // namespace
}  // namespace tagalong
