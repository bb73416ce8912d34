#pragma once
// The textbook formulation, kept as the baseline that fails: phi in double,
// 0 at the goal, 1 on obstacles and the border, red-black SOR until no value
// changes by more than `tol`. Far down a narrow passage phi is exactly 1.0
// and its gradient exactly 0, so a descent there cannot move.
#include <vector>

#include <Eigen/Core>

#include "planning/free_space.hpp"

namespace tagalong::planning {

struct PlainPotential {
  int width = 0, height = 0;
  std::vector<double> phi;  // 1.0 on blocked cells
  long sweeps = 0;
  double at(int ix, int iy) const {
    return (ix < 0 || iy < 0 || ix >= width || iy >= height) ? 1.0 : phi[std::size_t(iy) * width + ix];
  }
};

PlainPotential solve_plain_sor(const FreeMask& mask, Eigen::Vector2i goal, double tol = 1e-12,
                               long max_sweeps = 100000, double omega = 1.9);

// Steps to the lowest 8-neighbour (no corner cutting) while that is strictly
// lower; returns the number of steps made before reaching the goal or stalling.
struct PlainDescent {
  bool reached = false;
  long steps = 0;
};
PlainDescent descend_plain(const FreeMask& mask, const PlainPotential& pot, Eigen::Vector2i start,
                           Eigen::Vector2i goal);

}  // namespace tagalong::planning
