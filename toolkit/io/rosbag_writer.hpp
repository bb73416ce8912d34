#pragma once
// A log as a ROS1 bag: sensor_msgs/LaserScan, nav_msgs/Odometry,
// sensor_msgs/CompressedImage (encoded frames only) and
// geometry_msgs/PoseArray leg labels (stamp 0, received with their scan, as
// in the leg_tracker bags).
#include <string>

#include "core/log.hpp"

namespace tagalong::io {

struct RosbagTopics {
  std::string scan = "/scan", odom = "/odom", image = "/camera/image/compressed", legs = "/leg_cluster_positions";
  double scan_delay_s = 0.0;  // bag receive time = scan stamp + this
};

// False in builds without rosbag_storage (write_rosbag/read_rosbag throw).
bool rosbag_supported();
void write_rosbag(const Log& log, const std::string& path, const RosbagTopics& topics = {});

}  // namespace tagalong::io
