#include "experiments/mapping/removal_check.hpp"

#include <map>
#include <set>

#include "experiments/mapping/trajectory_eval.hpp"

namespace tagalong::eval {

std::vector<Eigen::Vector2d> tracked_people_at(const Log& log, std::size_t k) {
  if (k >= log.truth.size()) return {};
  std::vector<Eigen::Vector2d> people;
  if (log.truth[k].target) people.emplace_back(log.truth[k].target->x_m, log.truth[k].target->y_m);
  for (const auto& p : log.truth[k].others) people.emplace_back(p.x_m, p.y_m);
  return people;
}

RemovalCheck check_moving_object_removal(const Log& log, const mapping::OccupancyOptions& opt,
                                         const std::vector<Pose2>* map_poses) {
  RemovalCheck rc;
  if (log.truth.size() != log.scans.size() || log.scans.empty()) return rc;
  if (map_poses && map_poses->size() != log.scans.size()) return rc;
  std::vector<Pose2> poses, built;
  for (const auto& t : log.truth) poses.push_back(t.robot_world);
  if (map_poses) {
    // A map has no frame of its own: register it to the truth by the best
    // rigid fit of the trajectories (as for ATE); the drift left after that
    // counts against the figure.
    const Pose2 anchor = rigid_alignment(*map_poses, poses);
    for (const auto& p : *map_poses) built.push_back(anchor * p);
  } else {
    built = poses;
  }
  mapping::LogOddsMap m = mapping::LogOddsMap::for_trajectory(built, opt);
  std::map<std::pair<int, int>, int> person;  // cell -> last person id hit there
  std::set<std::pair<int, int>> wall;
  for (std::size_t k = 0; k < log.scans.size(); ++k) {
    const LaserScan& s = log.scans[k];
    m.integrate(s, built[k], tracked_people_at(log, k));
    const auto& owner = log.truth[k].beam_owner;
    if (owner.size() != s.size()) continue;
    ++rc.scans;
    const Pose2 sensor = poses[k] * s.mount;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!s.is_valid(i) || s.ranges_m[i] > opt.max_map_range_m) continue;
      const Eigen::Vector2i c = m.cell_of(sensor * s.point(i));
      if (owner[i] >= 0)
        person[{c.x(), c.y()}] = owner[i];
      else
        wall.insert({c.x(), c.y()});
    }
  }
  rc.available = rc.scans > 0;  // beam owners are the truth this needs
  const OccupancyGrid stat = m.static_map(), raw = m.raw_map();
  for (const auto& [c, id] : person) {
    if (wall.count(c) || !stat.in_bounds(c.first, c.second)) continue;
    ++rc.person_cells;
    const bool occ = stat.at(c.first, c.second) == Cell::Occupied;
    rc.person_occupied += occ;
    rc.target_occupied += occ && id == 0;
    rc.person_occupied_raw += raw.at(c.first, c.second) == Cell::Occupied;
    bool by_wall = false;
    for (int dy = -1; dy <= 1 && !by_wall; ++dy)
      for (int dx = -1; dx <= 1 && !by_wall; ++dx) by_wall = wall.count({c.first + dx, c.second + dy}) > 0;
    rc.person_occupied_by_wall += occ && by_wall;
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
