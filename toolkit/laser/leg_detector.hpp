#pragma once
// The range-pattern cue used as a leg detector: at every representative
// point the best leg template (Eq. 5-7) places its legs; each placed leg is a
// detection scored by that point's L, and detections closer than
// suppress_radius_m to a better one are dropped.
#include <vector>
#include <Eigen/Core>

#include "laser/leg_templates.hpp"

namespace tagalong::laser {

struct LegDetection {
  Eigen::Vector2d xy_m;  // leg centre, sensor frame
  double score = 0;
};

std::vector<LegDetection> detect_legs(const LaserScan& scan, const LegTemplateMatcher& matcher,
                                      double suppress_radius_m = 0.1, double max_range_m = 8.0);

}  // namespace tagalong::laser
