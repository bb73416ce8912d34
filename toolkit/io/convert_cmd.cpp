// `tagalong convert IN OUT.h5`: any log the readers know -> HDF5 log v1.
#include <CLI/CLI.hpp>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "core/command.hpp"
#include "io/read_options_cli.hpp"
#include "core/error.hpp"
#include "io/log_hdf5.hpp"
#include "io/log_reader.hpp"

namespace tagalong {
namespace {

struct ConvertOptions {
  std::string in, out;
  io::LogReadOptions read;
};

int run_convert(const ConvertOptions& o) {
  Log log = io::read_log(o.in, o.read);
  if (log.info.name.empty()) {
    std::string name = std::filesystem::path(o.in).filename().string();
    for (const char* ext : {".gz", ".log", ".bag", ".h5", ".txt"})
      if (name.size() > std::strlen(ext) && name.compare(name.size() - std::strlen(ext), std::string::npos, ext) == 0)
        name.resize(name.size() - std::strlen(ext));
    log.info.name = name;
  }
  io::write_log_hdf5(log, o.out);
  std::cout << o.out << ": " << log.scans.size() << " scans, " << log.odometry.size() << " odometry, "
            << log.frames.size() << " images, " << log.legs.size() << " leg labels from " << log.info.format << "\n";
  for (const auto& w : log.info.warnings) std::cerr << "warning: " << w << "\n";
  return 0;
}

const CommandRegistrar reg{"convert", "Convert a CARMEN, DP-SLAM, ROS bag (or HDF5) log to an HDF5 log",
                           [](CLI::App& sub) {
                             auto o = std::make_shared<ConvertOptions>();
                             sub.add_option("in", o->in, "input log")->required();
                             sub.add_option("out", o->out, "output .h5")->required();
                             io::add_read_options(sub, o->read);
                             return [o] { return run_convert(*o); };
                           }};

}  // namespace
}  // namespace tagalong
