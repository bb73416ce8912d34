#include "io/log_reader.hpp"

#include <cstring>
#include <fstream>

#include "core/error.hpp"
#include "io/log_hdf5.hpp"
#include "io/log_parsers.hpp"
#include "io/text_file.hpp"

namespace tagalong::io {

void finish_log(Log& log) {
  std::size_t bad = 0;
  for (auto& s : log.scans) bad += s.sanitize();
  log.info.invalid_beams = bad;
  log.info.non_monotonic_stamps = count_non_monotonic(log.scans);
  if (bad > 0)
    log.info.warnings.push_back(std::to_string(bad) +
                                " beams invalid (NaN, infinite, negative, below range_min or at/beyond range_max)");
  if (log.info.non_monotonic_stamps > 0)
    log.info.warnings.push_back(std::to_string(log.info.non_monotonic_stamps) +
                                " scans stamped earlier than the scan before them");
}

namespace {

// The first `n` bytes of the file (fewer if it is shorter).
std::string head_bytes(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "file not found or unreadable");
  std::string s(n, '\0');
  in.read(s.data(), std::streamsize(n));
  s.resize(std::size_t(in.gcount()));
  return s;
}

// Text formats: the first known message keyword in the first lines.
std::string detect_text(const std::string& path, std::string_view text) {
  std::string found;
  std::size_t lines = 0;
  for_each_line(text, [&](std::size_t, std::string_view line) {
    if (!found.empty() || ++lines > 2000) return;
    Tokens t(line);
    const std::string_view w = t.next();
    if (w == "FLASER" || w == "RLASER" || w == "ROBOTLASER1" || w == "ODOM" || w == "PARAM" || w == "SYNC" ||
        w == "TRUEPOS")
      found = "carmen";
    else if (w == "Odometry" || w == "Laser" || w == "ODOMETRY" || w == "LASER")
      found = "dpslam";
  });
  if (found.empty())
    throw InputError(path, "", "unknown log format (not HDF5, ROS bag, CARMEN or DP-SLAM text)");
  return found;
}

}  // namespace

std::string detect_log_format(const std::string& path) {
  const std::string head = head_bytes(path, 1 << 16);
  if (head.size() >= 8 && std::memcmp(head.data(), "\x89HDF\r\n\x1a\n", 8) == 0) return "hdf5";
  if (head.rfind("#ROSBAG V", 0) == 0) return "rosbag";
  if (head.size() >= 2 && std::uint8_t(head[0]) == 0x1f && std::uint8_t(head[1]) == 0x8b) {
    // Decompress the start only: enough lines to see the message types.
    const TextFile t = text_from_bytes(path, reinterpret_cast<const std::uint8_t*>(head.data()), head.size());
    return detect_text(path, t.text);
  }
  return detect_text(path, head);
}

Log read_log(const std::string& path, const LogReadOptions& opt) {
  const std::string fmt = detect_log_format(path);
  if (fmt == "hdf5") {
    Log log = read_log_hdf5(path);
    if (opt.max_scans > 0 && log.scans.size() > opt.max_scans) {
      const std::size_t n = opt.max_scans;
      log.scans.resize(n);
      if (log.scan_odometry.size() > n) log.scan_odometry.resize(n);
      if (log.reference_poses.size() > n) log.reference_poses.resize(n);
      if (log.truth.size() > n) log.truth.resize(n);
    }
    return log;
  }
  if (fmt == "rosbag") return read_rosbag(path, opt);
  if (fmt == "carmen") return read_carmen(path, opt);
  return read_dpslam(path, opt);
}

std::unique_ptr<LogSource> open_log(const std::string& path, const LogReadOptions& opt) {
  if (opt.max_scans == 0 && detect_log_format(path) == "hdf5") return open_log_hdf5(path);
  return make_log_source(read_log(path, opt));
}

}  // namespace tagalong::io
