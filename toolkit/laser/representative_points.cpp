#include "laser/representative_points.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tagalong::laser {

std::vector<RepresentativePoint> representative_points(const LaserScan& scan, const LaserOptions& opt) {
  const std::size_t n = scan.size();
  std::vector<RepresentativePoint> out;
  if (n == 0 || scan.valid.size() != n) return out;
  const double inf = std::numeric_limits<double>::infinity();
  const double inc = std::abs(double(scan.angle_increment_rad));
  std::vector<double> D(n, inf);
  double min_range = inf;
  for (std::size_t i = 0; i < n; ++i)
    if (scan.is_valid(i)) {
      D[i] = scan.ranges_m[i];
      min_range = std::min(min_range, D[i]);
    }
  // Largest window any neighbour can open (at the nearest range of the scan).
  std::size_t kmax = 0;
  if (std::isfinite(min_range) && inc > 0) {
    const double k = std::atan(opt.leg_gap_m / (2.0 * std::max(min_range, 0.05))) / inc;
    kmax = std::size_t(std::min(k, double(n)));
  }
  auto in_window = [&](std::size_t l, double Dj) {
    return std::isfinite(Dj) && double(l) * inc < std::atan(opt.leg_gap_m / (2.0 * Dj));
  };
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    double left = inf, right = inf;
    for (std::size_t l = 1; l <= kmax; ++l) {
      if (i >= l && in_window(l, D[i - l])) left = std::min(left, D[i - l]);
      if (i + l < n && in_window(l, D[i + l])) right = std::min(right, D[i + l]);
    }
    double U = D[i];
    bool filled = false;
    const double need = std::isfinite(D[i]) ? D[i] - opt.gap_min_depth_m : inf;
    if (left < need && right < need) {
      U = std::min(left, right);
      filled = true;
    }
    if (!std::isfinite(U)) continue;
    RepresentativePoint p;
    p.beam = i;
    p.angle_rad = scan.angle_rad(i);
    p.range_m = U;
    p.xy_m = {U * std::cos(p.angle_rad), U * std::sin(p.angle_rad)};
    p.filled = filled;
    out.push_back(p);
  }
  return out;
}

}  // namespace tagalong::laser
