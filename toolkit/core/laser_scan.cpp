#include "core/laser_scan.hpp"

#include <cmath>

namespace tagalong {

Eigen::Vector2d LaserScan::point(std::size_t i) const {
  const double a = angle_rad(i);
  const double r = ranges_m[i];
  return {r * std::cos(a), r * std::sin(a)};
}

std::size_t LaserScan::sanitize() {
  valid.assign(ranges_m.size(), 1);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < ranges_m.size(); ++i) {
    const float r = ranges_m[i];
    const bool ok = std::isfinite(r) && r >= 0.0f && r >= range_min_m &&
                    (range_max_m <= 0.0f || r < range_max_m);
    if (!ok) {
      valid[i] = 0;
      ++bad;
    }
  }
  return bad;
}

std::size_t LaserScan::valid_count() const {
  std::size_t n = 0;
  for (auto v : valid) n += v ? 1 : 0;
  return n;
}

}  // namespace tagalong
