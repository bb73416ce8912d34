#pragma once
// The simulated world: a static occupancy grid (walls) plus static obstacles
// (boxes, bins) that have a colour and may appear or vanish at given times.
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/occupancy_grid.hpp"

namespace tagalong::sim {

struct Rgb {
  std::uint8_t r = 128, g = 128, b = 128;
};

struct Obstacle {
  enum class Shape { Box, Cylinder };
  Shape shape = Shape::Box;
  double x_m = 0, y_m = 0, yaw_rad = 0;
  double size_x_m = 0.4, size_y_m = 0.4;  // box footprint
  double radius_m = 0.2;                  // cylinder
  double height_m = 0.8;
  Rgb colour;
  // texture: target in the scenario: the obstacle wears the target's own
  // colours, a patchwork of its cut-out (sim/appearance.hpp) stretched over
  // the obstacle's face; null = the plain colour.
  bool target_texture = false;
  std::shared_ptr<const cv::Mat> texture;  // BGR
  double appear_s = -std::numeric_limits<double>::infinity();
  double vanish_s = std::numeric_limits<double>::infinity();
  bool present(double t_s) const { return t_s >= appear_s && t_s < vanish_s; }
  // Distance from p to the obstacle's footprint (negative inside).
  double signed_distance(double px, double py) const;
};

// A corridor along +x from x = 0 to length, centred on y = 0, with walls of
// the given thickness, optional doorways into rooms behind either wall.
struct Doorway {
  double x_m = 0;            // doorway centre along the corridor
  double width_m = 0.9;
  bool left = true;          // +y wall
  double room_depth_m = 3.0;  // room behind the door (0 = just a gap onto open space)
  double room_width_m = 3.0;
};

struct CorridorSpec {
  double length_m = 30.0;
  double width_m = 2.0;  // the paper's corridor is about 2 m wide
  double wall_thickness_m = 0.2;
  double resolution_m = 0.05;
  std::vector<Doorway> doors;
};

struct World {
  OccupancyGrid grid;
  std::vector<Obstacle> obstacles;
  double wall_height_m = 2.5;
  // Walls are metal or concrete (the paper's corridor): colour and texture.
  Rgb wall_colour{170, 170, 165};
  Rgb floor_colour{150, 140, 120};
  std::string wall_material = "concrete";  // "concrete" or "metal"

  // True when the disc of radius r at (x, y) touches a wall cell.
  bool disc_hits_wall(double x, double y, double r) const;
  // Index of the first obstacle present at t that the disc touches, or -1.
  int disc_hits_obstacle(double x, double y, double r, double t_s) const;
};

OccupancyGrid make_corridor_grid(const CorridorSpec& spec);

}  // namespace tagalong::sim
