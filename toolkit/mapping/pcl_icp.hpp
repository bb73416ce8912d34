#pragma once
// Baseline: PCL's point-to-point IterativeClosestPoint with its 2-D
// transformation estimation (x, y, yaw), on the same prepared scans and the
// same seed as match_plicp. PCL stays inside pcl_icp.cpp.
#include "core/pose2.hpp"
#include "mapping/scan_points.hpp"

namespace tagalong::mapping {

struct PclIcpOptions {
  int max_iterations = 50;
  double max_corr_dist_m = 0.5;   // PCL's single gate; 0.5 m tolerates the seed errors of keyframes
  double transformation_epsilon = 1e-8;
  double fitness_epsilon = 1e-6;
  bool available() const;         // false when built without PCL
};

struct PclIcpResult {
  Pose2 motion;
  bool ok = false;
  bool converged = false;
};

PclIcpResult match_pcl_icp(const ScanPoints& reference, const ScanPoints& current, const Pose2& seed,
                           const PclIcpOptions& opt = {});

}  // namespace tagalong::mapping
