#include "laser/leg_detector.hpp"

#include <algorithm>
#include <cmath>

#include "laser/representative_points.hpp"

namespace tagalong::laser {

std::vector<LegDetection> detect_legs(const LaserScan& scan, const LegTemplateMatcher& m, double suppress, double max_range) {
  const auto pts = representative_points(scan, m.options());
  std::vector<LegDetection> cand;
  const double r = m.options().leg_radius_m;
  for (const auto& p : pts) {
    if (p.range_m > max_range) continue;
    const LegScore s = m.score(scan, p);
    if (s.best_template < 0) continue;
    const double c = std::cos(p.angle_rad), sn = std::sin(p.angle_rad);
    for (const auto& leg : m.options().templates[std::size_t(s.best_template)].legs) {
      // Leg centre in the template frame (along the ray, lateral +left), rotated to the beam.
      const double along = p.range_m + leg.depth_m + r, lat = leg.lateral_m;
      cand.push_back({{c * along - sn * lat, sn * along + c * lat}, s.L});
    }
  }
  std::sort(cand.begin(), cand.end(), [](const LegDetection& a, const LegDetection& b) { return a.score > b.score; });
  std::vector<LegDetection> out;
  const double s2 = suppress * suppress;
  for (const auto& d : cand) {
    bool near = false;
    for (const auto& o : out)
      if ((o.xy_m - d.xy_m).squaredNorm() < s2) {
        near = true;
        break;
      }
    if (!near) out.push_back(d);
  }
  return out;
}

}  // namespace tagalong::laser
