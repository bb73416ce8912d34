#include "planning/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace tagalong::planning {

std::size_t FreeMask::count_free() const { return std::size_t(std::count(free.begin(), free.end(), 1)); }

FreeMask inflate(const OccupancyGrid& grid, double radius_cells, bool unknown_is_obstacle) {
  FreeMask m;
  m.width = grid.width;
  m.height = grid.height;
  m.free.assign(grid.cells.size(), 0);
  if (grid.cells.empty()) return m;
  cv::Mat blocked(grid.height, grid.width, CV_8U);
  for (int iy = 0; iy < grid.height; ++iy)
    for (int ix = 0; ix < grid.width; ++ix) {
      const Cell c = grid.at(ix, iy);
      blocked.at<std::uint8_t>(iy, ix) = (c == Cell::Occupied || (unknown_is_obstacle && c == Cell::Unknown)) ? 1 : 0;
    }
  // Below one cell (by the disc's test) no other centre is within reach, NaN
  // inflates nothing, and with no blocked cell there is nothing to inflate
  // from (the transform then reports finite distances for every cell).
  if (radius_cells > 0 && radius_cells * radius_cells + 1e-9 >= 1 && cv::countNonZero(blocked) > 0) {
    // The exact Euclidean distance transform (Felzenszwalb and Huttenlocher;
    // OpenCV's DIST_MASK_PRECISE) from every cell to the nearest blocked one,
    // not a dilation by a disc: its cost does not grow with the radius. A
    // disc of 1e5 cells asked OpenCV for 40 GB, and one of a few thousand
    // cells made the dilation W H r^2 operations. Squared distances between
    // cell centres are integers, so "within the radius" is d^2 < floor(R^2) + 0.5
    // (the disc's test, R^2 + 1e-9 as before); the float distance is far
    // inside that margin for d below ~2000 cells, and a radius beyond the map
    // blocks every cell.
    cv::Mat dist;
    cv::distanceTransform(blocked == 0, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    const double limit = std::floor(std::min(radius_cells * radius_cells + 1e-9, 1e18)) + 0.5;
    for (int iy = 0; iy < grid.height; ++iy)
      for (int ix = 0; ix < grid.width; ++ix) {
        const double d = dist.at<float>(iy, ix);
        if (d * d < limit) blocked.at<std::uint8_t>(iy, ix) = 1;
      }
  }
  for (int iy = 0; iy < grid.height; ++iy)
    for (int ix = 0; ix < grid.width; ++ix)
      m.free[std::size_t(iy) * grid.width + ix] = blocked.at<std::uint8_t>(iy, ix) ? 0 : 1;
  return m;
}

std::vector<int> components(const FreeMask& mask) {
  std::vector<int> label(mask.free.size(), -1);
  std::vector<int> stack;
  int next = 0;
  for (std::size_t s = 0; s < mask.free.size(); ++s) {
    if (!mask.free[s] || label[s] >= 0) continue;
    label[s] = next;
    stack.assign(1, int(s));
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int ix = i % mask.width, iy = i / mask.width;
      const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (auto& d : nb) {
        const int jx = ix + d[0], jy = iy + d[1];
        if (!mask.is_free(jx, jy)) continue;
        const int j = jy * mask.width + jx;
        if (label[j] < 0) {
          label[j] = next;
          stack.push_back(j);
        }
      }
    }
    ++next;
  }
  return label;
}

}  // namespace tagalong::planning
