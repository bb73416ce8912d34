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
  // Beam j at offset l lies in the window of Eq. 1 when l * inc <
  // atan(W / 2 D_j), i.e. D_j < W / (2 tan(l * inc)) (tan is monotone below
  // pi/2): one threshold per offset instead of an atan per pair. kmax is the
  // largest offset any beam can reach (at the nearest range of the scan).
  std::vector<double> reach;  // reach[l] = largest D_j in the window at offset l
  if (std::isfinite(min_range) && inc > 0) {
    for (std::size_t l = 1; l <= n; ++l) {
      const double a = double(l) * inc;
      if (a >= M_PI / 2) break;
      const double d = opt.leg_gap_m / (2.0 * std::tan(a));
      if (!(min_range < d)) break;  // thresholds only shrink with l
      reach.push_back(d);
    }
  }
  const std::size_t kmax = reach.size();
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    double left = inf, right = inf;
    for (std::size_t l = 1; l <= kmax; ++l) {
      const double r = reach[l - 1];
      if (i >= l && D[i - l] < r) left = std::min(left, D[i - l]);
      if (i + l < n && D[i + l] < r) right = std::min(right, D[i + l]);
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
