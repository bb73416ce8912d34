#include "mapping/grid_crop.hpp"

#include <algorithm>

namespace tagalong::mapping {

OccupancyGrid crop_to_known(const OccupancyGrid& g, int pad) {
  int x0 = g.width, y0 = g.height, x1 = -1, y1 = -1;
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix)
      if (g.at(ix, iy) != Cell::Unknown) {
        x0 = std::min(x0, ix);
        x1 = std::max(x1, ix);
        y0 = std::min(y0, iy);
        y1 = std::max(y1, iy);
      }
  if (x1 < 0) return g;
  x0 = std::max(0, x0 - pad);
  y0 = std::max(0, y0 - pad);
  x1 = std::min(g.width - 1, x1 + pad);
  y1 = std::min(g.height - 1, y1 + pad);
  OccupancyGrid out(x1 - x0 + 1, y1 - y0 + 1, g.resolution_m);
  out.origin_m = g.origin_m + g.resolution_m * Eigen::Vector2d(x0, y0);
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) out.at(ix - x0, iy - y0) = g.at(ix, iy);
  return out;
}

}  // namespace tagalong::mapping
