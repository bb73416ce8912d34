#pragma once
// The LogReadOptions flags shared by the io commands (convert, info).
// Include only from *_cmd.cpp files (it needs CLI11).
#include <CLI/CLI.hpp>

#include "io/log_reader.hpp"

namespace tagalong::io {

inline void add_read_options(CLI::App& sub, LogReadOptions& o) {
  sub.add_option("--scan-topic", o.scan_topic, "ROS bag scan topic (CARMEN: FLASER, RLASER or ROBOTLASER1)");
  sub.add_option("--odom-topic", o.odom_topic, "ROS bag odometry topic");
  sub.add_option("--image-topic", o.image_topic, "ROS bag image topic");
  sub.add_option("--legs-topic", o.legs_topic, "ROS bag leg label topic (geometry_msgs/PoseArray)");
  sub.add_option("--max-scans", o.max_scans, "keep the first N scans (0 = all)");
  sub.add_option("--carmen-range-max", o.carmen_range_max_m, "CARMEN FLASER/RLASER range limit in m (0 = auto)");
}

}  // namespace tagalong::io
