#pragma once
// How much two scans contradict each other at a given motion: points of one
// scan lying where the other scan's beams passed through (a wall drawn in
// space the other laser saw free), counted in the seeing scan's own polar
// grid: a point at range r on the bearing of beam j violates when beams j-1,
// j and j+1 all returned from beyond r + margin. No correspondences and no
// grid: a few operations per point. Unlike the overlay score it tells a
// rotation that lays a wall across a seen corridor from one that merely
// lays points beside it.
#include <cstddef>

#include "core/pose2.hpp"
#include "mapping/scan_points.hpp"

namespace tagalong::mapping {

struct FreeSpaceViolations {
  std::size_t checked = 0;     // points that fell within the other scan's field of view
  std::size_t violations = 0;  // of them in its seen-free space
};

// Both ways: `current`'s points in `reference`'s free space at `motion`
// (current base in the reference base frame), and `reference`'s points in
// `current`'s free space at its inverse.
FreeSpaceViolations free_space_violations(const ScanPoints& reference, const ScanPoints& current, const Pose2& motion,
                                          double margin_m = 0.15);

// Whether the point `p` (in `seer`'s base frame) lies in `seer`'s seen-free
// space: on the bearing of beam j, beams j-1, j and j+1 all returned from
// beyond its range + margin_m. False outside the field of view.
bool in_seen_free_space(const ScanPoints& seer, const Eigen::Vector2d& p, double margin_m = 0.15);

// Whether `motion` lays more than `margin` more points in seen-free space
// than `seed` does (MappingOptions::match_free_space_margin).
bool more_in_free_space(const ScanPoints& reference, const ScanPoints& current, const Pose2& seed, const Pose2& motion,
                        double margin);

}  // namespace tagalong::mapping
