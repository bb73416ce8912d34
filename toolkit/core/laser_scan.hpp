#pragma once
// One planar laser scan. Beams whose range is NaN, infinite, negative, below
// range_min or beyond range_max are marked invalid and their range is never
// to be used as a number (the stored value is kept only for round trips).
#include <cstdint>
#include <vector>
#include <Eigen/Core>
#include "core/pose2.hpp"

namespace tagalong {

struct LaserScan {
  double stamp_s = 0;
  float angle_min_rad = 0;
  float angle_increment_rad = 0;
  float range_min_m = 0;
  float range_max_m = 0;
  std::vector<float> ranges_m;
  std::vector<std::uint8_t> valid;  // 1 = usable range, 0 = invalid beam
  // Sensor pose in the robot base frame (x forward, y left). The LMS200 of the
  // paper sits at 300 mm above the floor; height is kept for the camera link.
  Pose2 mount;
  double mount_height_m = 0.3;

  std::size_t size() const { return ranges_m.size(); }
  double angle_rad(std::size_t i) const { return angle_min_rad + angle_increment_rad * double(i); }
  bool is_valid(std::size_t i) const { return valid[i] != 0; }
  // Beam end point in the sensor frame.
  Eigen::Vector2d point(std::size_t i) const;
  // Recomputes `valid` from the ranges and limits; returns how many beams
  // were marked invalid. A beam exactly at range_max is invalid (max-range
  // readings carry no return).
  std::size_t sanitize();
  std::size_t valid_count() const;
};

}  // namespace tagalong
