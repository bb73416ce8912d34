#include "planning/plain_potential.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace tagalong::planning {

PlainPotential solve_plain_sor(const FreeMask& mask, Eigen::Vector2i goal, double tol, long max_sweeps,
                               double omega) {
  if (!mask.is_free(goal.x(), goal.y())) throw InputError("", "goal", "the goal is off the map or inside an obstacle");
  PlainPotential p;
  p.width = mask.width;
  p.height = mask.height;
  p.phi.assign(mask.free.size(), 1.0);
  const std::size_t gi = std::size_t(goal.y()) * p.width + goal.x();
  p.phi[gi] = 0.0;
  for (double change = 1; change > tol && p.sweeps < max_sweeps; ++p.sweeps) {
    change = 0;
    for (int colour = 0; colour < 2; ++colour)
      for (int iy = 0; iy < p.height; ++iy)
        for (int ix = (iy + colour) & 1; ix < p.width; ix += 2) {
          const std::size_t i = std::size_t(iy) * p.width + ix;
          if (!mask.free[i] || i == gi) continue;
          const double g = 0.25 * (p.at(ix + 1, iy) + p.at(ix - 1, iy) + p.at(ix, iy + 1) + p.at(ix, iy - 1));
          const double v = std::clamp(p.phi[i] + omega * (g - p.phi[i]), 0.0, 1.0);
          change = std::max(change, std::abs(v - p.phi[i]));
          p.phi[i] = v;
        }
  }
  return p;
}

PlainDescent descend_plain(const FreeMask& mask, const PlainPotential& pot, Eigen::Vector2i start,
                           Eigen::Vector2i goal) {
  PlainDescent d;
  Eigen::Vector2i c = start;
  const long cap = long(mask.free.size()) + 1;
  while (c != goal && d.steps < cap) {
    Eigen::Vector2i best = c;
    double best_v = pot.at(c.x(), c.y());
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const int nx = c.x() + dx, ny = c.y() + dy;
        if (!mask.is_free(nx, ny)) continue;
        if (dx && dy && (!mask.is_free(c.x() + dx, c.y()) || !mask.is_free(c.x(), c.y() + dy))) continue;
        if (pot.at(nx, ny) < best_v) best_v = pot.at(nx, ny), best = {nx, ny};
      }
    if (best == c) break;  // flat: exactly equal neighbours, the stall
    c = best;
    ++d.steps;
  }
  d.reached = (c == goal);
  return d;
}

}  // namespace tagalong::planning
