#include "mapping/grid_ray_caster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace tagalong::mapping {

GridRayCaster::GridRayCaster(const OccupancyGrid& grid) : grid_(grid) {
  pw_ = grid.width + 2;
  ph_ = grid.height + 2;
  occ_.assign(std::size_t(pw_) * ph_, 2);
  for (int iy = 0; iy < grid.height; ++iy)
    for (int ix = 0; ix < grid.width; ++ix)
      occ_[std::size_t(iy + 1) * pw_ + ix + 1] = grid.at(ix, iy) == Cell::Free ? 0 : 1;
  // Chebyshev distance (in cells) from each free cell to the nearest wall or
  // border cell: cells closer than that are all free, so rays may jump.
  cv::Mat free_cells(ph_, pw_, CV_8U);
  for (std::size_t i = 0; i < occ_.size(); ++i) free_cells.data[i] = occ_[i] == 0 ? 255 : 0;
  cv::Mat dist;
  cv::distanceTransform(free_cells, dist, cv::DIST_C, 3);
  jump_.resize(occ_.size());
  for (std::size_t i = 0; i < occ_.size(); ++i)
    jump_[i] = std::uint8_t(std::min(255.0f, dist.ptr<float>(0)[i]));
}

GridHit GridRayCaster::cast(double ox, double oy, double dx, double dy, double max_range_m) const {
  const double res = grid_.resolution_m;
  const double gx = (ox - grid_.origin_m.x()) / res, gy = (oy - grid_.origin_m.y()) / res;
  if (!(gx >= 0 && gy >= 0 && gx < grid_.width && gy < grid_.height)) return {max_range_m, false, false};
  {
    const long idx0 = long(int(gy) + 1) * pw_ + int(gx) + 1;
    if (occ_[idx0] == 1) return {0.0, true, false};
  }
  const double inf = std::numeric_limits<double>::infinity();
  const double tmax = max_range_m / res;  // everything below is in cells
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  const long step_x = sx, step_y = sy * long(pw_);
  const double adx = std::abs(dx), ady = std::abs(dy);
  const double tdx = adx > 0 ? 1.0 / adx : inf, tdy = ady > 0 ? 1.0 / ady : inf;
  double t = 0;
  for (;;) {
    // Free space: jump by the Chebyshev distance to the nearest wall minus
    // one cell; every cell the jump passes is free.
    const double px = gx + t * dx, py = gy + t * dy;
    const int ix = int(std::floor(px)), iy = int(std::floor(py));
    if (ix < 0 || iy < 0 || ix >= grid_.width || iy >= grid_.height) return {max_range_m, false, false};
    long idx = long(iy + 1) * pw_ + ix + 1;
    const int d = jump_[idx];
    if (d >= 2) {
      t += d - 1;
      if (t >= tmax) return {max_range_m, false, false};
      continue;
    }
    // Near walls: exact cell-by-cell traversal from this point.
    double tmx = adx > 0 ? t + (dx > 0 ? ix + 1 - px : px - ix) / adx : inf;
    double tmy = ady > 0 ? t + (dy > 0 ? iy + 1 - py : py - iy) / ady : inf;
    for (;;) {
      double tn;
      bool xf;
      if (tmx < tmy) {
        tn = tmx;
        tmx += tdx;
        idx += step_x;
        xf = true;
      } else {
        tn = tmy;
        tmy += tdy;
        idx += step_y;
        xf = false;
      }
      if (tn >= tmax) return {max_range_m, false, false};
      const std::uint8_t c = occ_[idx];
      if (c == 1) return {tn * res, true, xf};
      if (c == 2) return {max_range_m, false, false};
      if (jump_[idx] >= 3) {
        // Back in open space: resume jumping just inside this cell.
        t = tn;
        break;
      }
    }
  }
}

}  // namespace tagalong::mapping
