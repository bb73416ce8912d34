#pragma once
// Where the robot is on its map on the way back. Dead reckoning alone drifts
// (a heading drift of 0.1 deg/s puts the robot ~0.4 m off after 9 m), so each
// return scan is aligned to a virtual scan of the map: the real scan's beams
// cast in the map (mapping/grid_ray_caster.hpp) from the dead-reckoned pose,
// then PLICP (mapping/plicp.hpp) from the identity. The match is a
// measurement, fused with the dead reckoning by a Kalman update: the
// match's covariance (PLICP's Censi-style estimate: large along a corridor)
// against the odometry's, grown step by step. A featureless corridor's length
// thus stays with the odometry, and a match that the odometry contradicts
// (Mahalanobis gate) is refused. Hand-written: a 3x3 filter is a few lines
// of Eigen, and the robot-frame match has to be mapped into it anyway.
#include <vector>
#include <Eigen/Core>

#include "core/laser_scan.hpp"
#include "core/occupancy_grid.hpp"
#include "core/pose2.hpp"
#include "mapping/grid_ray_caster.hpp"
#include "mapping/mapping_options.hpp"
#include "mapping/plicp.hpp"

namespace tagalong::robot {

struct LocalizerOptions {
  double max_range_m = 4.0;                // only returns this near are matched (see mission_options.hpp)
  double max_correction_m = 0.3;           // a match moving the pose more is refused outright
  double max_correction_rad = 10.0 * M_PI / 180.0;
  double odometry_sigma_rel = 0.02;        // 1-sigma odometry error per metre / radian travelled
  double heading_drift_radps = 0.003;      // 1-sigma heading drift per second
  double match_covariance_scale = 1.0;     // PLICP's covariance is right in shape, not calibrated in scale
  double gate_chi2 = 11.34;                // 3 dof, 99 %
};

struct Localized {
  Pose2 pose;              // the fused pose (the prediction when nothing was fused)
  bool corrected = false;  // the match was fused
  mapping::PlIcpResult match;
  double mahalanobis2 = 0;
};

class MapLocalizer {
 public:
  MapLocalizer(const OccupancyGrid& map, const mapping::MappingOptions& opt, LocalizerOptions lo);
  // Starts at `pose` with this uncertainty (1 sigma); the defaults suit the
  // map's own end pose, which the map was built around.
  void reset(const Pose2& pose, double sigma_m = 0.01, double sigma_rad = 0.0055);
  // One step: the odometry increment since the last step (base frame), dt,
  // and the scan taken there. Returns the fused pose.
  Localized step(const Pose2& odom_increment, double dt_s, const LaserScan& scan);
  const Pose2& pose() const { return pose_; }
  const Eigen::Matrix3d& covariance() const { return P_; }
  // The virtual scan from `robot` (the real scan's beams; a beam that meets
  // no wall, or an unknown cell first, is invalid). `known_m`, if given, gets
  // per beam how far the map is known along it (range_max when to the wall).
  LaserScan virtual_scan(const LaserScan& like, const Pose2& robot, std::vector<float>* known_m = nullptr) const;

 private:
  mapping::PlIcpResult match(const LaserScan& scan, const Pose2& predicted) const;

  mapping::GridRayCaster caster_;
  mapping::MappingOptions opt_;
  LocalizerOptions lo_;
  Pose2 pose_;
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();  // (x, y, theta) in map axes
};

}  // namespace tagalong::robot
