#pragma once
// Where the robot is on its map on the way back. Dead reckoning alone drifts
// (a heading drift of 0.1 deg/s puts the robot ~0.4 m off after 9 m), so each
// return scan is aligned to a virtual scan of the map: the real scan's beams
// cast in the map (mapping/grid_ray_caster.hpp) from the dead-reckoned pose,
// then PLICP (mapping/plicp.hpp) from the identity. A match that failed, or
// that moves the pose more than the bounds, keeps dead reckoning;
// directions the map cannot see (a corridor's length) stay at dead reckoning
// by PLICP's degeneracy rule.
#include <memory>
#include <vector>

#include "core/laser_scan.hpp"
#include "core/occupancy_grid.hpp"
#include "core/pose2.hpp"
#include "mapping/grid_ray_caster.hpp"
#include "mapping/mapping_options.hpp"
#include "mapping/plicp.hpp"

namespace tagalong::robot {

struct Localized {
  Pose2 pose;              // corrected, or the prediction
  bool corrected = false;
  mapping::PlIcpResult match;
};

class MapLocalizer {
 public:
  // Only returns within max_range_m are matched: the outward map is best
  // near the path, and far returns seen in the opposite direction (the end of
  // a corridor) would pull a featureless corridor's length onto artefacts.
  MapLocalizer(const OccupancyGrid& map, const mapping::MappingOptions& opt, double max_correction_m,
               double max_correction_rad, double max_range_m);
  Localized localize(const LaserScan& scan, const Pose2& predicted) const;
  // The virtual scan from `robot` (the real scan's beams; a beam that meets
  // no wall, or an unknown cell first, is invalid). `known_m`, if given, gets
  // per beam how far the map is known along it (range_max when to the wall).
  LaserScan virtual_scan(const LaserScan& like, const Pose2& robot, std::vector<float>* known_m = nullptr) const;

 private:
  mapping::GridRayCaster caster_;
  mapping::MappingOptions opt_;
  double max_m_, max_rad_, max_range_m_;
};

}  // namespace tagalong::robot
