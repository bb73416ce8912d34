#include "robot/map_localizer.hpp"

#include <algorithm>
#include <cmath>

#include "mapping/scan_points.hpp"

namespace tagalong::robot {

MapLocalizer::MapLocalizer(const OccupancyGrid& map, const mapping::MappingOptions& opt, double max_m, double max_rad,
                           double max_range_m)
    : caster_(map), opt_(opt), max_m_(max_m), max_rad_(max_rad), max_range_m_(max_range_m) {}

LaserScan MapLocalizer::virtual_scan(const LaserScan& like, const Pose2& robot, std::vector<float>* known_m) const {
  LaserScan v = like;
  const Pose2 sensor = robot * like.mount;
  const OccupancyGrid& g = caster_.grid();
  if (known_m) known_m->assign(v.size(), float(like.range_max_m));
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double a = sensor.theta_rad + like.angle_rad(i), dx = std::cos(a), dy = std::sin(a);
    const mapping::GridHit h = caster_.cast(sensor.x_m, sensor.y_m, dx, dy, std::min(double(like.range_max_m), max_range_m_ + 0.5));
    bool wall = h.hit && h.t_m < std::min(double(like.range_max_m), max_range_m_ + 0.5);
    if (wall) {
      // The caster stops at walls and at unknown cells; only a wall is a
      // surface the real laser can see.
      const Eigen::Vector2i c =
          g.cell_of({sensor.x_m + dx * (h.t_m + 0.25 * g.resolution_m), sensor.y_m + dy * (h.t_m + 0.25 * g.resolution_m)});
      wall = g.in_bounds(c.x(), c.y()) && g.at(c.x(), c.y()) == Cell::Occupied;
      if (!wall && known_m) (*known_m)[i] = float(h.t_m);
    }
    v.ranges_m[i] = float(wall ? h.t_m : like.range_max_m);
    v.valid[i] = wall ? 1 : 0;
  }
  return v;
}

Localized MapLocalizer::localize(const LaserScan& scan, const Pose2& predicted) const {
  Localized out;
  out.pose = predicted;
  std::vector<float> known_m;
  const mapping::ScanPoints ref = mapping::prepare_scan(virtual_scan(scan, predicted, &known_m), opt_.points);
  // Real returns beyond what the outward way saw along their beam (behind
  // the start, say) have nothing in the map to match, and near the edge of
  // the known region they would pull the pose onto the wrong walls.
  LaserScan seen = scan;
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (seen.is_valid(i) && (seen.ranges_m[i] > known_m[i] + 0.1f || seen.ranges_m[i] > max_range_m_)) seen.valid[i] = 0;
  const mapping::ScanPoints cur = mapping::prepare_scan(seen, opt_.points);
  out.match = mapping::match_plicp(ref, cur, Pose2(), opt_.icp);
  const Pose2& m = out.match.motion;
  if (out.match.ok && std::hypot(m.x_m, m.y_m) <= max_m_ && std::abs(m.theta_rad) <= max_rad_) {
    out.pose = predicted * m;
    out.corrected = true;
  }
  return out;
}

}  // namespace tagalong::robot
