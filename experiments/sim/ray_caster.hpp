#pragma once
// The simulator's 2-D ray casting: the grid walls by toolkit/mapping's exact
// traversal (mapping/grid_ray_caster.hpp), plus analytic circles (legs, bins)
// and oriented boxes. A scan first walks the grid for every beam, then each
// circle/box updates only the beams inside its angular extent, so people and
// obstacles cost almost nothing per beam.
#include <cstdint>
#include <vector>

#include "core/occupancy_grid.hpp"
#include "core/pose2.hpp"
#include "mapping/grid_ray_caster.hpp"

namespace tagalong::sim {

struct Circle {
  double x_m, y_m, r_m;
  std::int16_t owner;  // person id, or -1 for static things
};

struct OrientedBox {
  double x_m, y_m, yaw_rad, half_x_m, half_y_m;
  std::int16_t owner;
};

using mapping::GridHit;
using mapping::GridRayCaster;

// Beams i = 0..n-1 at angle angle_min + i * inc from the sensor heading.
struct ScanRays {
  double x_m = 0, y_m = 0, theta_rad = 0;
  double angle_min_rad = -M_PI / 2, increment_rad = M_PI / 360;
  int beams = 361;
  double max_range_m = 8.0;
};

// Fills ranges (max_range when no return) and owner (-1 = walls/obstacles/none).
void cast_scan(const GridRayCaster& grid, const ScanRays& rays, const std::vector<Circle>& circles,
               const std::vector<OrientedBox>& boxes, std::vector<float>& ranges_m,
               std::vector<std::int16_t>& owner);

// Distance along the unit ray to the circle / box; negative when missed or
// when the origin is inside.
double ray_circle(double ox, double oy, double dx, double dy, const Circle& c);
double ray_box(double ox, double oy, double dx, double dy, const OrientedBox& b);

}  // namespace tagalong::sim
