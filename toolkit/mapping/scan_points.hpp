#pragma once
// A laser scan prepared for scan matching: the valid beam end points in the
// robot base frame, kept in beam (angular) order, with a line normal per point
// fitted to its neighbours. Prepared once per scan and used both as the
// current scan of one pair and the reference of the next.
#include <vector>
#include <Eigen/Core>

#include "core/laser_scan.hpp"
#include "core/pose2.hpp"

namespace tagalong::mapping {

struct ScanPointsOptions {
  double max_range_m = 30.0;        // farther returns are not matched (sparse, noisy)
  int normal_half_window = 3;       // neighbours each side used for the line fit
  double normal_max_gap_m = 0.3;    // neighbours farther than this (plus range*inc) are another surface
  double normal_max_flatness = 0.2; // smallest/largest eigenvalue of the fit above this: no line (corner, clutter)
};

struct ScanPoints {
  Pose2 mount;                     // sensor in base frame
  double angle_min_rad = 0, angle_increment_rad = 0;
  int beams = 0;
  std::vector<Eigen::Vector2d> pts;     // base frame
  std::vector<float> range_m;           // sensor range of each point
  std::vector<int> beam;                // beam index of each point (ascending)
  std::vector<int> point_of_beam;       // beam -> point index, -1 when invalid
  std::vector<Eigen::Vector2d> normal;  // unit normal in base frame (valid where has_normal)
  std::vector<std::uint8_t> has_normal;
  // Where has_normal: how far the point's surface reaches along the tangent
  // t = (-n.y, n.x) each way, half the gap to the same-surface neighbour on
  // that side (0 at a surface's end). A matched point within this reach lies
  // on the surface; beyond it, it is off the surface's end.
  std::vector<float> reach_pos_m, reach_neg_m;
  std::size_t size() const { return pts.size(); }
};

ScanPoints prepare_scan(const LaserScan& scan, const ScanPointsOptions& opt = {});

}  // namespace tagalong::mapping
