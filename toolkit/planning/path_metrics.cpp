#include "planning/path_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace tagalong::planning {

double path_length(const std::vector<Eigen::Vector2d>& pts) {
  double s = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) s += (pts[i] - pts[i - 1]).norm();
  return s;
}

ClearanceField::ClearanceField(const FreeMask& mask) : mask_(mask) {
  // A one-cell blocked frame stands for the map border.
  cv::Mat freem = cv::Mat::zeros(mask.height + 2, mask.width + 2, CV_8U);
  for (int iy = 0; iy < mask.height; ++iy)
    for (int ix = 0; ix < mask.width; ++ix)
      freem.at<std::uint8_t>(iy + 1, ix + 1) = mask.free[std::size_t(iy) * mask.width + ix] ? 255 : 0;
  cv::distanceTransform(freem, centre_dist_, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
}

double ClearanceField::clearance(const Eigen::Vector2d& p) const {
  const int cx = int(std::floor(p.x())), cy = int(std::floor(p.y()));
  if (!mask_.is_free(cx, cy)) return 0.0;
  const double dc = centre_dist_.at<float>(cy + 1, cx + 1);
  constexpr int kExact = 6;
  if (dc > kExact) return dc - (p - Eigen::Vector2d(cx + 0.5, cy + 0.5)).norm() - M_SQRT1_2;
  double best = 1e300;
  const int r = kExact + 1;
  for (int jy = cy - r; jy <= cy + r; ++jy)
    for (int jx = cx - r; jx <= cx + r; ++jx) {
      if (mask_.is_free(jx, jy)) continue;
      const double dx = std::max({double(jx) - p.x(), 0.0, p.x() - (jx + 1.0)});
      const double dy = std::max({double(jy) - p.y(), 0.0, p.y() - (jy + 1.0)});
      best = std::min(best, std::hypot(dx, dy));
    }
  return best;
}

namespace {
template <typename F>
void sample_path(const std::vector<Eigen::Vector2d>& pts, double step, F&& f) {
  if (pts.size() == 1) f(pts[0]);
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Eigen::Vector2d a = pts[i - 1], b = pts[i];
    const int n = std::max(1, int(std::ceil((b - a).norm() / step)));
    for (int k = (i == 1 ? 0 : 1); k <= n; ++k)
      if (!f(a + (b - a) * (double(k) / n))) return;
  }
}
}  // namespace

double ClearanceField::min_clearance(const std::vector<Eigen::Vector2d>& pts, double step) const {
  double m = 1e300;
  sample_path(pts, step, [&](const Eigen::Vector2d& q) {
    m = std::min(m, clearance(q));
    return true;
  });
  return pts.empty() ? 0.0 : m;
}

bool ClearanceField::collides(const std::vector<Eigen::Vector2d>& pts, double step) const {
  bool hit = false;
  sample_path(pts, step, [&](const Eigen::Vector2d& q) {
    if (!mask_.is_free(int(std::floor(q.x())), int(std::floor(q.y())))) hit = true;
    return !hit;
  });
  return hit;
}

}  // namespace tagalong::planning
