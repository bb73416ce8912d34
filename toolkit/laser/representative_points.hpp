#pragma once
// Representative points of a scan (paper Eq. 1-2): one per beam at the beam's
// range, except that a beam looking through the gap between two legs is
// pulled forward to the legs' range, so that the person's centre gets a point.
#include <cstddef>
#include <vector>
#include <Eigen/Core>

#include "core/laser_scan.hpp"
#include "laser/laser_options.hpp"

namespace tagalong::laser {

struct RepresentativePoint {
  std::size_t beam = 0;   // beam index in the scan
  double angle_rad = 0;   // beam angle, sensor frame
  double range_m = 0;     // U(theta)
  Eigen::Vector2d xy_m;   // (U cos theta, U sin theta), sensor frame
  bool filled = false;    // U < D: set by the between-legs rule
};

// Beams that are invalid and not filled give no point. Our reading of Eq. 1-2:
// a neighbour j of beam i is inside the window when its lateral offset at its
// own range is below W/2, i.e. |j - i| * increment < atan(W / (2 D(j))); beam i
// is filled when each side holds a neighbour nearer than D(i) by at least
// gap_min_depth_m (invalid D(i) counts as infinitely far), and then
// U(i) = min of those neighbours' ranges.
std::vector<RepresentativePoint> representative_points(const LaserScan& scan, const LaserOptions& opt);

}  // namespace tagalong::laser
