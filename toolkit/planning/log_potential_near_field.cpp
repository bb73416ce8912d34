// Why relax the near field first: a new obstacle changes U by nats only
// near itself (right behind it, and in pockets whose exits it nearly seals)
// and smoothly elsewhere. The multigrid re-solve's linear form
// (log_potential_multigrid.cpp) needs U0 good to O(1) in every cell: its
// stopping test is relative per cell, and where phi = exp(U0 - U) is tiny
// BiCGStab's 2-norm cannot resolve it. Gauss-Seidel driven by a work list of
// the cells whose residual exceeds a loose tolerance takes the large,
// nonlinear, local part at the cost of the cells it touches, and leaves
// every residual below that tolerance: the state the full solve's Newton
// steps hand to the linear form, without their global passes.
//
// Why not a fixed window with the previous U held outside (solved exactly):
// measured on rooms/8room_000, a window of 12 cells left residual 0.55 on its
// border (the change is still nats there, behind a door) and the linear form
// needed 20 BiCGStab iterations (4 cells: 16, 8: 41); the work list leaves
// no residual above its tolerance anywhere. Why 0.1 (PlanningOptions): 0.01
// relaxed 10k-144k cells (2.5-9 ms CPU) for the same 11-12 BiCGStab
// iterations on rooms and random512-10-0; 0.001 ran out of its budget.
//
// What it does not buy: the change is not small away from the obstacle
// (rooms/8room_000: U rises by up to 2.4 nats over 37k cells behind a door),
// so the linear form still needs 4-12 global BiCGStab iterations (two
// rounds, see resolve_near_field_first), against 1-4 Newton steps and 4-6
// iterations after them when Newton goes first.
#include "planning/log_potential_near_field.hpp"

#include <algorithm>
#include <cmath>

namespace tagalong::planning {

RelaxStats relax_above(const FreeMask& mask, const std::vector<Eigen::Vector2i>& newly_blocked, double tol,
                       double max_updates, std::uint8_t* flags, int* ring, std::size_t ring_cells, LogPotential& pot) {
  RelaxStats rs;
  const int w = mask.width;
  const std::size_t goal = std::size_t(pot.goal.y()) * w + pot.goal.x();
  const std::size_t cap = ring_cells;
  std::size_t head = 0, count = 0;
  auto push_neighbours = [&](int ix, int iy) {
    const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (auto& d : nb) {
      const int jx = ix + d[0], jy = iy + d[1];
      if (!mask.is_free(jx, jy)) continue;
      const std::size_t j = std::size_t(jy) * w + jx;
      if (flags[j] != 1 || j == goal) continue;
      flags[j] = 2;
      ring[(head + count++) % cap] = int(j);
    }
  };
  for (const auto& c : newly_blocked)
    if (mask.in_bounds(c.x(), c.y())) push_neighbours(c.x(), c.y());
  while (count > 0) {
    const int c = ring[head];
    head = (head + 1) % cap, --count;
    flags[c] = 1;
    const int ix = c % w, iy = c / w;
    const double g = gauss_seidel_value(mask, pot, ix, iy), u = pot.u[c];
    if (!(std::abs(g - u) > tol)) {
      rs.residual = std::max(rs.residual, std::abs(g - u));
      continue;
    }
    if (double(rs.updates) >= max_updates) {
      rs.exhausted = true;
      break;
    }
    pot.u[c] = g;
    ++rs.updates;
    push_neighbours(ix, iy);
  }
  // Leave the flags as found: cells still queued go back to 1.
  for (; count > 0; --count, head = (head + 1) % cap) flags[ring[head]] = 1;
  return rs;
}

}  // namespace tagalong::planning
