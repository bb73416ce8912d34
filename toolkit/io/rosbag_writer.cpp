// Writes a log as a ROS1 bag (LaserScan, Odometry, CompressedImage,
// PoseArray), so logs made here can be replayed in ROS and so the bag reader
// is tested on made bags.
#include "io/rosbag_writer.hpp"

#include <cmath>

#include "core/error.hpp"

#ifdef TAGALONG_HAVE_ROSBAG
#include <geometry_msgs/PoseArray.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/LaserScan.h>
#endif

namespace tagalong::io {

bool rosbag_supported() {
#ifdef TAGALONG_HAVE_ROSBAG
  return true;
#else
  return false;
#endif
}

#ifndef TAGALONG_HAVE_ROSBAG
void write_rosbag(const Log&, const std::string& path, const RosbagTopics&) {
  throw RuntimeError(path + ": this build has no ROS bag support");
}
#else

namespace {
ros::Time stamp(double t_s) { return t_s > 0 ? ros::Time(t_s) : ros::Time(0, 1); }
}  // namespace

void write_rosbag(const Log& log, const std::string& path, const RosbagTopics& topics) {
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (std::size_t k = 0; k < log.scans.size(); ++k) {
      const LaserScan& s = log.scans[k];
      sensor_msgs::LaserScan m;
      m.header.seq = std::uint32_t(k);
      m.header.stamp = stamp(s.stamp_s);
      m.header.frame_id = "laser";
      m.angle_min = s.angle_min_rad;
      m.angle_increment = s.angle_increment_rad;
      m.angle_max = float(s.angle_rad(s.size() > 0 ? s.size() - 1 : 0));
      m.range_min = s.range_min_m;
      m.range_max = s.range_max_m;
      m.ranges = s.ranges_m;
      const ros::Time t = stamp(s.stamp_s + topics.scan_delay_s);
      bag.write(topics.scan, t, m);
      for (const LegLabels& l : log.legs) {
        if (l.stamp_s != s.stamp_s) continue;
        geometry_msgs::PoseArray p;  // the leg_tracker bags leave the stamp 0
        p.header.frame_id = "laser";
        for (const auto& x : l.legs_m) {
          geometry_msgs::Pose q;
          q.position.x = x.x();
          q.position.y = x.y();
          q.orientation.w = 1;
          p.poses.push_back(q);
        }
        bag.write(topics.legs, t, p);
      }
    }
    for (const auto& o : log.odometry) {
      nav_msgs::Odometry m;
      m.header.stamp = stamp(o.stamp_s);
      m.header.frame_id = "odom";
      m.pose.pose.position.x = o.pose.x_m;
      m.pose.pose.position.y = o.pose.y_m;
      m.pose.pose.orientation.z = std::sin(o.pose.theta_rad / 2);
      m.pose.pose.orientation.w = std::cos(o.pose.theta_rad / 2);
      m.twist.twist.linear.x = o.v_mps;
      m.twist.twist.angular.z = o.w_radps;
      bag.write(topics.odom, stamp(o.stamp_s), m);
    }
    for (const auto& f : log.frames) {
      if (f.encoding != "jpeg" && f.encoding != "png")
        throw RuntimeError(path + ": write_rosbag writes encoded frames only, not " + f.encoding);
      sensor_msgs::CompressedImage m;
      m.header.stamp = stamp(f.stamp_s);
      m.format = f.encoding;
      m.data = f.data;
      bag.write(topics.image, stamp(f.stamp_s), m);
    }
    bag.close();
  } catch (const rosbag::BagException& e) {
    throw RuntimeError(path + ": cannot write ROS bag: " + e.what());
  }
}
#endif

}  // namespace tagalong::io
