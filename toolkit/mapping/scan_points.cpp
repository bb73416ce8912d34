#include "mapping/scan_points.hpp"

#include <cmath>
#include <Eigen/Eigenvalues>

namespace tagalong::mapping {

ScanPoints prepare_scan(const LaserScan& scan, const ScanPointsOptions& opt) {
  ScanPoints sp;
  sp.mount = scan.mount;
  sp.angle_min_rad = scan.angle_min_rad;
  sp.angle_increment_rad = scan.angle_increment_rad;
  sp.beams = int(scan.size());
  sp.point_of_beam.assign(scan.size(), -1);
  const bool have_valid = scan.valid.size() == scan.size();
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float r = scan.ranges_m[i];
    // Re-check the range even where `valid` says yes: a reader that forgot to
    // sanitize must not feed NaN into the solver.
    if ((have_valid && !scan.is_valid(i)) || !std::isfinite(r) || r <= 0.0f || r > opt.max_range_m) continue;
    if (scan.range_max_m > 0 && r >= scan.range_max_m) continue;
    if (r < scan.range_min_m) continue;
    sp.point_of_beam[i] = int(sp.pts.size());
    sp.pts.push_back(scan.mount * scan.point(i));
    sp.range_m.push_back(r);
    sp.beam.push_back(int(i));
  }
  const std::size_t n = sp.pts.size();
  sp.normal.assign(n, Eigen::Vector2d::Zero());
  sp.has_normal.assign(n, 0);
  sp.reach_pos_m.assign(n, 0.0f);
  sp.reach_neg_m.assign(n, 0.0f);
  const double inc = std::abs(sp.angle_increment_rad);
  for (std::size_t k = 0; k < n; ++k) {
    // Neighbours in beam order on the same surface: consecutive points whose
    // gap stays below a range-scaled bound.
    Eigen::Vector2d sum = sp.pts[k];
    Eigen::Matrix2d sq = sp.pts[k] * sp.pts[k].transpose();
    int count = 1;
    long first_neighbour[2] = {-1, -1};
    for (int dir : {-1, 1}) {
      std::size_t prev = k;
      for (int s = 1; s <= opt.normal_half_window; ++s) {
        const long j = long(k) + dir * s;
        if (j < 0 || j >= long(n)) break;
        if (std::abs(sp.beam[j] - sp.beam[prev]) > 2) break;  // a hole in the scan
        const double gap = opt.normal_max_gap_m + 3.0 * sp.range_m[j] * inc;
        if ((sp.pts[j] - sp.pts[prev]).norm() > gap) break;
        if (s == 1) first_neighbour[dir > 0] = j;
        sum += sp.pts[j];
        sq += sp.pts[j] * sp.pts[j].transpose();
        ++count;
        prev = std::size_t(j);
      }
    }
    if (count < 3) continue;
    const Eigen::Vector2d mean = sum / count;
    const Eigen::Matrix2d cov = sq / count - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    const double l0 = es.eigenvalues()(0), l1 = es.eigenvalues()(1);
    if (!(l1 > 0) || l0 / l1 > opt.normal_max_flatness) continue;
    sp.normal[k] = es.eigenvectors().col(0).normalized();
    sp.has_normal[k] = 1;
    const Eigen::Vector2d t(-sp.normal[k].y(), sp.normal[k].x());
    for (const long j : first_neighbour) {
      if (j < 0) continue;
      const double along = t.dot(sp.pts[std::size_t(j)] - sp.pts[k]);
      float& reach = along > 0 ? sp.reach_pos_m[k] : sp.reach_neg_m[k];
      reach = std::max(reach, float(0.5 * std::abs(along)));
    }
  }
  return sp;
}

}  // namespace tagalong::mapping
