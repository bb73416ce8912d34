// Links libtagalong from an install prefix and uses a core type; prints the
// composed pose so the test can check the library really ran.
#include <cstdio>
#include "core/pose2.hpp"
#include "core/laser_scan.hpp"

int main() {
  tagalong::LaserScan s;
  s.range_max_m = 8.0f;
  s.ranges_m = {1.0f, 9.0f};
  const std::size_t bad = s.sanitize();  // defined in the shared library
  const tagalong::Pose2 p = tagalong::Pose2(1, 0, 0) * tagalong::Pose2(1, 0, 0);
  std::printf("%.1f %zu\n", p.x_m, bad);
  return (p.x_m == 2.0 && bad == 1) ? 0 : 1;
}
