#include "experiments/mapping/removal_check.hpp"

#include <set>

namespace tagalong::eval {

RemovalCheck check_moving_object_removal(const Log& log, const mapping::OccupancyOptions& opt) {
  RemovalCheck rc;
  if (log.truth.size() != log.scans.size() || log.scans.empty()) return rc;
  std::vector<Pose2> poses;
  for (const auto& t : log.truth) poses.push_back(t.robot_world);
  mapping::LogOddsMap m = mapping::LogOddsMap::for_trajectory(poses, opt);
  std::set<std::pair<int, int>> person, wall;
  for (std::size_t k = 0; k < log.scans.size(); ++k) {
    const LaserScan& s = log.scans[k];
    m.integrate(s, poses[k]);
    const auto& owner = log.truth[k].beam_owner;
    if (owner.size() != s.size()) continue;
    const Pose2 sensor = poses[k] * s.mount;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!s.is_valid(i) || s.ranges_m[i] > opt.max_map_range_m) continue;
      const Eigen::Vector2i c = m.cell_of(sensor * s.point(i));
      (owner[i] >= 0 ? person : wall).insert({c.x(), c.y()});
    }
  }
  rc.available = true;
  const OccupancyGrid stat = m.static_map(), raw = m.raw_map();
  for (const auto& c : person) {
    if (wall.count(c) || !stat.in_bounds(c.first, c.second)) continue;
    ++rc.person_cells;
    rc.person_occupied += stat.at(c.first, c.second) == Cell::Occupied;
    rc.person_occupied_raw += raw.at(c.first, c.second) == Cell::Occupied;
  }
  for (const auto& c : wall) {
    if (!stat.in_bounds(c.first, c.second)) continue;
    ++rc.wall_cells;
    rc.wall_present += stat.at(c.first, c.second) == Cell::Occupied;
    bool near = false;
    for (int dy = -1; dy <= 1 && !near; ++dy)
      for (int dx = -1; dx <= 1 && !near; ++dx)
        near = stat.in_bounds(c.first + dx, c.second + dy) && stat.at(c.first + dx, c.second + dy) == Cell::Occupied;
    rc.wall_near += near;
  }
  return rc;
}

}  // namespace tagalong::eval
