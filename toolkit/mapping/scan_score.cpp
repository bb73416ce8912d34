#include "mapping/scan_score.hpp"

#include <algorithm>
#include <cmath>

namespace tagalong::mapping {

ScanScoreField::ScanScoreField(const ScanPoints& ref, const ScanScoreOptions& opt) : opt_(opt) {
  inv_res_ = 1.0 / opt.resolution_m;
  const int rad = std::max(1, int(std::ceil(3.0 * opt.sigma_m * inv_res_)));
  Eigen::Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(ref.size());
  for (std::size_t k = 0; k < ref.size(); ++k) {
    if (ref.range_m[k] > opt.max_range_m) continue;
    pts.push_back(ref.pts[k]);
    lo = lo.cwiseMin(ref.pts[k]);
    hi = hi.cwiseMax(ref.pts[k]);
  }
  if (pts.empty()) return;
  origin_m_ = lo.array() - (rad + 1) * opt.resolution_m;
  width_ = int(std::ceil((hi.x() - origin_m_.x()) * inv_res_)) + rad + 2;
  height_ = int(std::ceil((hi.y() - origin_m_.y()) * inv_res_)) + rad + 2;
  table_.assign(std::size_t(width_) * height_, 0);
  // Stamp the kernel around each point, keeping the maximum (the nearest
  // point decides). Distances are from the point to the cell centre.
  const double k2 = 1.0 / (2.0 * opt.sigma_m * opt.sigma_m);
  for (const auto& p : pts) {
    const Eigen::Vector2d q = (p - origin_m_) * inv_res_;
    const int cx = int(std::floor(q.x())), cy = int(std::floor(q.y()));
    for (int dy = -rad; dy <= rad; ++dy) {
      const int y = cy + dy;
      const double ddy = (y + 0.5 - q.y()) * opt.resolution_m;
      for (int dx = -rad; dx <= rad; ++dx) {
        const int x = cx + dx;
        const double ddx = (x + 0.5 - q.x()) * opt.resolution_m;
        const auto v = std::uint8_t(std::lround(255.0 * std::exp(-(ddx * ddx + ddy * ddy) * k2)));
        std::uint8_t& c = table_[std::size_t(y) * width_ + x];
        c = std::max(c, v);
      }
    }
  }
}

double ScanScoreField::score_points(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& t) const {
  if (pts.empty() || table_.empty() || !t.allFinite()) return 0.0;
  long sum = 0;
  const double ox = (t.x() - origin_m_.x()) * inv_res_, oy = (t.y() - origin_m_.y()) * inv_res_;
  for (const auto& p : pts) {
    // Bounds in double first: a wild pose must not overflow the cast (NaN fails too).
    const double fx = std::floor(p.x() * inv_res_ + ox), fy = std::floor(p.y() * inv_res_ + oy);
    if (!(fx >= 0 && fy >= 0 && fx < width_ && fy < height_)) continue;
    sum += table_[std::size_t(fy) * width_ + std::size_t(fx)];
  }
  return double(sum) / (255.0 * double(pts.size()));
}

double ScanScoreField::score(const ScanPoints& cur, const Pose2& motion) const {
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(cur.size());
  const double c = std::cos(motion.theta_rad), s = std::sin(motion.theta_rad);
  for (const auto& q : cur.pts) pts.emplace_back(c * q.x() - s * q.y(), s * q.x() + c * q.y());
  return score_points(pts, motion.translation());
}

}  // namespace tagalong::mapping
