#pragma once
// Any log a user brings: the format is chosen from the content (HDF5 magic,
// ROS bag header, CARMEN or DP-SLAM lines), gzip handled transparently.
#include <string>
#include <vector>

#include "core/log.hpp"

namespace tagalong::io {

struct LogReadOptions {
  // ROS bags: topics to take (empty: the first of each supported type).
  std::string scan_topic, odom_topic, image_topic, legs_topic;
  std::size_t max_scans = 0;  // 0 = all
};

Log read_log(const std::string& path, const LogReadOptions& opt = {});
Log read_carmen(const std::string& path, const LogReadOptions& opt = {});
Log read_dpslam(const std::string& path, const LogReadOptions& opt = {});
Log read_rosbag(const std::string& path, const LogReadOptions& opt = {});

}  // namespace tagalong::io
