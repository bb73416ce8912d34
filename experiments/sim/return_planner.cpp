#include "experiments/sim/return_planner.hpp"

#include <cmath>
#include <cstdio>

namespace tagalong::sim {

namespace {
OccupancyGrid known_map(const World& w, double t_s, std::vector<bool>& known) {
  OccupancyGrid g = w.grid;
  known.assign(w.obstacles.size(), false);
  for (std::size_t i = 0; i < w.obstacles.size(); ++i) {
    const Obstacle& o = w.obstacles[i];
    if (!o.present(t_s)) continue;
    known[i] = true;
    const double r = std::hypot(o.size_x_m, o.size_y_m) + o.radius_m;
    for (double x = o.x_m - r; x <= o.x_m + r; x += 0.5 * g.resolution_m)
      for (double y = o.y_m - r; y <= o.y_m + r; y += 0.5 * g.resolution_m) {
        const Eigen::Vector2i c = g.cell_of({x, y});
        if (g.in_bounds(c.x(), c.y()) && o.signed_distance(x, y) <= 0) g.cells[g.index(c.x(), c.y())] = Cell::Occupied;
      }
  }
  return g;
}
}  // namespace

ReturnPlanner::ReturnPlanner(const World& world, double t_s, const Eigen::Vector2d& home_m)
    : world_(world), home_(home_m), planner_(known_map(world, t_s, known_)) {}

std::vector<Eigen::Vector2d> ReturnPlanner::plan(const Eigen::Vector2d& from_m) {
  ++plans;
  const planning::PlanResult r = planner_.plan(from_m, home_);
  if (!r.ok()) {
    message = std::string(planning::to_string(r.status)) + ": " + r.message;
    return {};
  }
  return r.path_m;
}

std::vector<Eigen::Vector2i> ReturnPlanner::cells_of(const Obstacle& o) const {
  const OccupancyGrid& g = planner_.grid();
  std::vector<Eigen::Vector2i> out;
  const double r = std::hypot(o.size_x_m, o.size_y_m) + o.radius_m;
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      const Eigen::Vector2d c = g.origin_m + (Eigen::Vector2d(ix, iy).array() + 0.5).matrix() * g.resolution_m;
      if (std::abs(c.x() - o.x_m) > r || std::abs(c.y() - o.y_m) > r) continue;
      if (o.signed_distance(c.x(), c.y()) <= 0.5 * g.resolution_m) out.emplace_back(ix, iy);
    }
  return out;
}

bool ReturnPlanner::sees_new_obstacle(const LaserScan& scan, const Pose2& robot, double t_s,
                                      std::vector<Eigen::Vector2d>& path) {
  std::vector<Eigen::Vector2i> cells;
  for (std::size_t k = 0; k < world_.obstacles.size(); ++k) {
    const Obstacle& o = world_.obstacles[k];
    if (known_[k] || !o.present(t_s)) continue;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (!scan.is_valid(i)) continue;
      const Eigen::Vector2d p = robot * (scan.mount * scan.point(i));
      if (o.signed_distance(p.x(), p.y()) < 0.05) {
        known_[k] = true;
        const auto c = cells_of(o);
        cells.insert(cells.end(), c.begin(), c.end());
        break;
      }
    }
  }
  if (cells.empty()) return false;
  ++plans;
  const planning::PlanResult r = planner_.add_obstacles_and_replan(cells, robot.translation());
  if (!r.ok()) {
    message = std::string(planning::to_string(r.status)) + ": " + r.message;
    return false;
  }
  path = r.path_m;
  return true;
}

std::string path_text(const std::vector<Eigen::Vector2d>& path) {
  std::string out;
  Eigen::Vector2d last(1e18, 1e18);
  char buf[48];
  for (std::size_t i = 0; i < path.size(); ++i) {
    if ((path[i] - last).norm() < 0.1 && i + 1 < path.size()) continue;
    last = path[i];
    std::snprintf(buf, sizeof buf, "%s%.3f,%.3f", out.empty() ? "" : ";", path[i].x(), path[i].y());
    out += buf;
  }
  return out;
}

}  // namespace tagalong::sim
