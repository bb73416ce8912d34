#pragma once
// The near field of a re-solve: after new obstacles, log-space Gauss-Seidel
// from the previous potential wherever a cell's residual exceeds a
// tolerance. The multigrid re-solve runs it to a loose one first (see
// log_potential_near_field.cpp for why); the work-list re-solve of the other
// solvers (resolve_warm) is this relaxation run to the stated tolerance.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "planning/free_space.hpp"
#include "planning/log_potential.hpp"

namespace tagalong::planning {

struct RelaxStats {
  long updates = 0;        // cell updates done
  bool exhausted = false;  // stopped at max_updates with cells still above tol
  double residual = 0;     // largest residual of a visited cell left as it was
};

// Relaxes, by a first-in first-out work list, the free cells around
// `newly_blocked` whose log-space residual |U - U_gs| exceeds `tol`, and
// their neighbours in turn, until none does or after `max_updates` updates.
// `flags` has a byte per cell: 0 = not connected to the goal (never
// touched), 1 = connected; a queued cell is 2 while queued. `ring` is the
// work list's storage, `ring_cells` entries: at least the number of cells
// flagged 1 other than the goal (each is queued at most once at a time; the
// goal never). Allocates nothing. The goal cell stays at its value.
RelaxStats relax_above(const FreeMask& mask, const std::vector<Eigen::Vector2i>& newly_blocked, double tol,
                       double max_updates, std::uint8_t* flags, int* ring, std::size_t ring_cells, LogPotential& pot);

}  // namespace tagalong::planning
