#pragma once
// Grid maps in and out: MovingAI .map/.map.scen, ROS map_server .pgm + .yaml,
// PNG pictures. All into the one OccupancyGrid of core/.
#include <string>
#include <vector>

#include "core/occupancy_grid.hpp"

namespace tagalong::io {

// MovingAI maps have no metric scale; they load at 1 m per cell with the
// origin at 0, and file row r becomes iy = height-1-r (so pictures look like
// the file). A scenario's (x, y) maps to cell (x, height-1-y): use
// movingai_cell() for that.
OccupancyGrid read_movingai_map(const std::string& path);

struct MovingAiProblem {
  int bucket = 0;
  std::string map;
  int map_width = 0, map_height = 0;
  int start_x = 0, start_y = 0, goal_x = 0, goal_y = 0;  // file coordinates
  double optimal_length = 0;
};
std::vector<MovingAiProblem> read_movingai_scen(const std::string& path);
// File (x, y) -> grid cell (ix, iy) for a map of the given height.
inline Eigen::Vector2i movingai_cell(int x, int y, int map_height) { return {x, map_height - 1 - y}; }

OccupancyGrid read_map_server(const std::string& yaml_path);
void write_map_server(const OccupancyGrid& grid, const std::string& yaml_path);
void write_map_png(const OccupancyGrid& grid, const std::string& png_path);
// By extension: .map, .yaml, .pgm (with a .yaml beside it), .png.
OccupancyGrid read_map(const std::string& path);

}  // namespace tagalong::io
