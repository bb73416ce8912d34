#include "planning/grid_astar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace tagalong::planning {

std::optional<GridPath> astar(const FreeMask& mask, Eigen::Vector2i start, Eigen::Vector2i goal) {
  if (!mask.is_free(start.x(), start.y()) || !mask.is_free(goal.x(), goal.y())) return std::nullopt;
  const int w = mask.width;
  const std::size_t n = mask.free.size();
  constexpr double kSqrt2 = 1.4142135623730951;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> g(n, inf);
  std::vector<int> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  auto octile = [&](int ix, int iy) {
    const double dx = std::abs(ix - goal.x()), dy = std::abs(iy - goal.y());
    return std::max(dx, dy) + (kSqrt2 - 1) * std::min(dx, dy);
  };
  using Item = std::pair<double, int>;  // f, cell
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int s = start.y() * w + start.x(), t = goal.y() * w + goal.x();
  g[s] = 0;
  open.push({octile(start.x(), start.y()), s});
  while (!open.empty()) {
    const int i = open.top().second;
    open.pop();
    if (closed[i]) continue;
    closed[i] = 1;
    if (i == t) break;
    const int ix = i % w, iy = i / w;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const int jx = ix + dx, jy = iy + dy;
        if (!mask.is_free(jx, jy)) continue;
        if (dx && dy && (!mask.is_free(ix + dx, iy) || !mask.is_free(ix, iy + dy))) continue;
        const int j = jy * w + jx;
        if (closed[j]) continue;
        const double ng = g[i] + ((dx && dy) ? kSqrt2 : 1.0);
        if (ng < g[j]) {
          g[j] = ng;
          parent[j] = i;
          open.push({ng + octile(jx, jy), j});
        }
      }
  }
  if (!closed[t]) return std::nullopt;
  GridPath p;
  p.length_cells = g[t];
  for (int i = t; i != -1; i = parent[i]) p.cells.emplace_back(i % w, i / w);
  std::reverse(p.cells.begin(), p.cells.end());
  return p;
}

}  // namespace tagalong::planning
