#pragma once
// Descent of the log potential from a start point to the goal.
// Points are in cell units: cell (ix, iy) spans [ix, ix+1) x [iy, iy+1), its
// centre is (ix + 0.5, iy + 0.5).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "planning/log_potential.hpp"

namespace tagalong::planning {

enum class DescentStatus { Reached, Stalled };

struct Descent {
  DescentStatus status = DescentStatus::Stalled;
  std::vector<Eigen::Vector2d> points;  // start first; the last is within one cell of the goal centre
  long gradient_steps = 0, neighbour_steps = 0;
};

// Gradient descent on U with bilinear interpolation between the four
// surrounding cell centres, step `step_cells`. Where the interpolation square
// touches a blocked cell or the gradient vanishes, it steps to the lowest
// 8-neighbour instead (no corner cutting). Every step strictly lowers the
// interpolated U, and a discrete harmonic function has a strictly lower
// neighbour at every free cell but the goal, so the descent cannot stall on
// a converged field; it is capped anyway (status Stalled) so it never loops.
// The start must be in a reachable cell.
Descent descend(const FreeMask& mask, const LogPotential& pot, Eigen::Vector2d start_cells, double step_cells = 0.5);

}  // namespace tagalong::planning
