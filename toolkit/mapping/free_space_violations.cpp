#include "mapping/free_space_violations.hpp"

#include <cmath>

namespace tagalong::mapping {
namespace {

// Whether the point `s` (in `seer`'s sensor frame) is in its field of view
// (beams j-1..j+1 exist), and whether it lies in its seen-free space.
struct Seen {
  bool in_view = false, free = false;
};
Seen seen_from(const ScanPoints& seer, const Eigen::Vector2d& s, double margin_m) {
  Seen out;
  if (seer.beams < 3 || !(std::abs(seer.angle_increment_rad) > 0)) return out;
  const double r = s.norm();
  const int j = int(std::lround((std::atan2(s.y(), s.x()) - seer.angle_min_rad) / seer.angle_increment_rad));
  if (j < 1 || j + 1 >= seer.beams) return out;
  out.in_view = true;
  // A beam's return, or -1 where it had none that counts (invalid, too far).
  auto range_of = [&](int i) { const int k = seer.point_of_beam[i]; return k < 0 ? -1.0 : double(seer.range_m[k]); };
  out.free = true;
  for (int d = -1; d <= 1 && out.free; ++d) out.free = range_of(j + d) > r + margin_m;
  return out;
}

// `pts` (moved by `motion` into `seer`'s base frame) against `seer`'s beams.
void one_way(const ScanPoints& seer, const ScanPoints& pts, const Pose2& motion, double margin_m,
             FreeSpaceViolations& out) {
  const Pose2 to_sensor = seer.mount.inverse() * motion;
  for (const auto& q : pts.pts) {
    const Seen s = seen_from(seer, to_sensor * q, margin_m);
    out.checked += s.in_view;
    out.violations += s.free;
  }
}

}  // namespace

bool in_seen_free_space(const ScanPoints& seer, const Eigen::Vector2d& p, double margin_m) {
  return seen_from(seer, seer.mount.inverse() * p, margin_m).free;
}

FreeSpaceViolations free_space_violations(const ScanPoints& reference, const ScanPoints& current, const Pose2& motion,
                                          double margin_m) {
  FreeSpaceViolations out;
  one_way(reference, current, motion, margin_m, out);
  one_way(current, reference, motion.inverse(), margin_m, out);
  return out;
}

bool more_in_free_space(const ScanPoints& reference, const ScanPoints& current, const Pose2& seed, const Pose2& motion,
                        double margin) {
  const double at_seed = double(free_space_violations(reference, current, seed).violations);
  return double(free_space_violations(reference, current, motion).violations) > at_seed + margin;
}

}  // namespace tagalong::mapping
