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
  const int r = int(std::floor(radius_cells + 1e-9));
  if (r >= 1) {
    // A disc structuring element: cell centres within radius_cells.
    cv::Mat disc = cv::Mat::zeros(2 * r + 1, 2 * r + 1, CV_8U);
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (dx * dx + dy * dy <= radius_cells * radius_cells + 1e-9) disc.at<std::uint8_t>(dy + r, dx + r) = 1;
    cv::dilate(blocked, blocked, disc, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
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
