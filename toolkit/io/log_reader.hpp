#pragma once
// Any log a user brings: the format is chosen from the content (HDF5 magic,
// ROS bag header, CARMEN or DP-SLAM lines), gzip handled transparently.
#include <memory>
#include <string>
#include <vector>

#include "core/log.hpp"

namespace tagalong::io {

struct LogReadOptions {
  // ROS bags: topics to take (empty: the first of each supported type).
  std::string scan_topic, odom_topic, image_topic, legs_topic;
  // CARMEN: the laser message type to take ("FLASER", "RLASER",
  // "ROBOTLASER1"); empty: the first seen (the scan_topic field doubles).
  std::size_t max_scans = 0;  // 0 = all
  // CARMEN FLASER/RLASER lines carry no range limit, and each Radish log
  // writes "no return" as its own near-constant maximum (50, 51.05-51.16,
  // 81.83, 81.87-81.91 m). 0 = auto: when at least 0.1 % of the beams lie
  // within 1 % of the log's largest reading (if >= 8 m), over twice as many
  // as in the 2 % below that band, the cluster is "no return" and
  // range_max is set at its lower edge (so those beams are invalid); else
  // range_max is just above the largest reading. A value > 0 fixes it.
  // ROBOTLASER1 lines give their own.
  double carmen_range_max_m = 0;
  // DP-SLAM text logs: the SICK at 8.191 m maximum; no stamps in the file, so
  // scans are stamped k * dpslam_period_s.
  double dpslam_range_max_m = 8.191;
  double dpslam_period_s = 0.1;
};

// What read_log would read the file as: "hdf5", "rosbag", "carmen",
// "dpslam"; InputError when none fits.
std::string detect_log_format(const std::string& path);

Log read_log(const std::string& path, const LogReadOptions& opt = {});
Log read_carmen(const std::string& path, const LogReadOptions& opt = {});
Log read_dpslam(const std::string& path, const LogReadOptions& opt = {});
Log read_rosbag(const std::string& path, const LogReadOptions& opt = {});
// Frame by frame for any format: HDF5 streams from the file; the text and
// bag formats are parsed whole first.
std::unique_ptr<LogSource> open_log(const std::string& path, const LogReadOptions& opt = {});

}  // namespace tagalong::io
