#include "experiments/sim/world.hpp"

#include <algorithm>
#include <cmath>

namespace tagalong::sim {

double Obstacle::signed_distance(double px, double py) const {
  const double dx = px - x_m, dy = py - y_m;
  if (shape == Shape::Cylinder) return std::hypot(dx, dy) - radius_m;
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double lx = std::abs(c * dx + s * dy) - 0.5 * size_x_m;
  const double ly = std::abs(-s * dx + c * dy) - 0.5 * size_y_m;
  const double out = std::hypot(std::max(lx, 0.0), std::max(ly, 0.0));
  return out > 0 ? out : std::max(lx, ly);
}

bool World::disc_hits_wall(double x, double y, double r) const {
  const Eigen::Vector2i lo = grid.cell_of({x - r, y - r});
  const Eigen::Vector2i hi = grid.cell_of({x + r, y + r});
  for (int iy = lo.y(); iy <= hi.y(); ++iy)
    for (int ix = lo.x(); ix <= hi.x(); ++ix) {
      if (grid.in_bounds(ix, iy) && grid.at(ix, iy) == Cell::Free) continue;
      // Nearest point of the cell square to the disc centre.
      const Eigen::Vector2d c0 = grid.origin_m + grid.resolution_m * Eigen::Vector2d(ix, iy);
      const double nx = std::clamp(x, c0.x(), c0.x() + grid.resolution_m);
      const double ny = std::clamp(y, c0.y(), c0.y() + grid.resolution_m);
      if (std::hypot(nx - x, ny - y) < r) return true;
    }
  return false;
}

int World::disc_hits_obstacle(double x, double y, double r, double t_s) const {
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    if (obstacles[i].present(t_s) && obstacles[i].signed_distance(x, y) < r) return int(i);
  return -1;
}

namespace {
void fill_rect(OccupancyGrid& g, double x0, double y0, double x1, double y1, Cell c) {
  // Cells whose centre lies inside [x0,x1) x [y0,y1).
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      const Eigen::Vector2d p = g.cell_center(ix, iy);
      if (p.x() >= x0 && p.x() < x1 && p.y() >= y0 && p.y() < y1) g.at(ix, iy) = c;
    }
}
}  // namespace

OccupancyGrid make_corridor_grid(const CorridorSpec& s) {
  const double w2 = 0.5 * s.width_m, t = s.wall_thickness_m;
  double room = 0;
  for (const auto& d : s.doors) room = std::max(room, d.room_depth_m + t);
  // Margin of one wall thickness plus rooms around the corridor; walls sit on
  // cell boundaries because every extent is a multiple of the resolution.
  const double margin = t + room + s.resolution_m;
  const double x_min = -t - s.resolution_m, x_max = s.length_m + t + s.resolution_m;
  const double y_min = -w2 - margin, y_max = w2 + margin;
  OccupancyGrid g(int(std::lround((x_max - x_min) / s.resolution_m)),
                  int(std::lround((y_max - y_min) / s.resolution_m)), s.resolution_m, Cell::Unknown);
  g.origin_m = {x_min, y_min};
  // Solid block of wall, then carve the corridor, rooms and doorways.
  fill_rect(g, x_min, y_min, x_max, y_max, Cell::Occupied);
  fill_rect(g, 0, -w2, s.length_m, w2, Cell::Free);
  for (const auto& d : s.doors) {
    const double dx0 = d.x_m - 0.5 * d.width_m, dx1 = d.x_m + 0.5 * d.width_m;
    if (d.left) fill_rect(g, dx0, w2 - 0.01, dx1, w2 + t, Cell::Free);
    else fill_rect(g, dx0, -w2 - t, dx1, -w2 + 0.01, Cell::Free);
    if (d.room_depth_m > 0) {
      const double rx0 = d.x_m - 0.5 * d.room_width_m, rx1 = d.x_m + 0.5 * d.room_width_m;
      if (d.left) fill_rect(g, rx0, w2 + t, rx1, w2 + t + d.room_depth_m, Cell::Free);
      else fill_rect(g, rx0, -w2 - t - d.room_depth_m, rx1, -w2 - t, Cell::Free);
    }
  }
  return g;
}

}  // namespace tagalong::sim
