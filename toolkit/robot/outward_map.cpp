#include "robot/outward_map.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "mapping/grid_crop.hpp"
#include "mapping/log_odds_map.hpp"

namespace tagalong::robot {

OutwardMap build_outward_map(const Log& rec, const std::vector<std::vector<Eigen::Vector2d>>& people,
                             const MissionOptions& o) {
  if (rec.scans.empty()) throw RuntimeError("the outward way has no scans to map");
  auto people_at = [&people](std::size_t k) {
    return k < people.size() ? people[k] : std::vector<Eigen::Vector2d>{};
  };
  OutwardMap out;
  out.trajectory = mapping::build_trajectory(rec, mapping::Matcher::PlIcp, o.mapping, people_at);
  mapping::LogOddsMap lo = mapping::LogOddsMap::for_trajectory(out.trajectory.poses, o.mapping.grid);
  for (std::size_t k = 0; k < rec.scans.size(); ++k) lo.integrate(rec.scans[k], out.trajectory.poses[k], people_at(k));
  out.moving_cells = lo.moving_cells();
  OccupancyGrid g = lo.static_map();
  const int r = int(std::ceil(o.footprint_radius_m / g.resolution_m));
  const double r2 = std::pow(o.footprint_radius_m / g.resolution_m, 2);
  for (const Pose2& p : out.trajectory.poses) {
    const Eigen::Vector2i c = g.cell_of(p.translation());
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (dx * dx + dy * dy <= r2 && g.in_bounds(c.x() + dx, c.y() + dy) &&
            g.at(c.x() + dx, c.y() + dy) == Cell::Unknown)
          g.at(c.x() + dx, c.y() + dy) = Cell::Free;
  }
  out.grid = mapping::crop_to_known(g);
  return out;
}

}  // namespace tagalong::robot
