#include "tracking/person_region.hpp"

#include <algorithm>
#include <cmath>

namespace tagalong::tracking {

std::optional<cv::Rect> person_box(const CameraModel& cam, const Eigen::Vector2d& p, const PersonRegionOptions& opt) {
  const Eigen::Vector2d cam_xy(cam.mount().x_m, cam.mount().y_m);
  const Eigen::Vector2d ray = p - cam_xy;
  if (ray.norm() < 1e-6) return std::nullopt;
  // Half the width across the line of sight, so the box is symmetric about the person.
  const Eigen::Vector2d side = Eigen::Vector2d(-ray.y(), ray.x()).normalized() * (opt.width_m / 2);
  const auto head = cam.project({p.x(), p.y(), opt.height_m});
  const auto foot = cam.project({p.x(), p.y(), 0.0});
  const auto l = cam.project({p.x() + side.x(), p.y() + side.y(), opt.height_m / 2});
  const auto r = cam.project({p.x() - side.x(), p.y() - side.y(), opt.height_m / 2});
  if (!head || !foot || !l || !r) return std::nullopt;
  const double x0 = std::min(l->x(), r->x()), x1 = std::max(l->x(), r->x());
  const double y0 = std::min(head->y(), foot->y()), y1 = std::max(head->y(), foot->y());
  if (!(std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) && std::isfinite(y1))) return std::nullopt;
  if (y1 - y0 < opt.min_height_px) return std::nullopt;
  // Guard against absurd boxes (a point at the camera) before rounding to int.
  if (x1 - x0 > 1e5 || y1 - y0 > 1e5) return std::nullopt;
  return cv::Rect(int(std::lround(x0)), int(std::lround(y0)), std::max(1, int(std::lround(x1 - x0))),
                  std::max(1, int(std::lround(y1 - y0))));
}

double visible_share(const cv::Rect& box, const cv::Size& image) {
  if (box.area() <= 0) return 0;
  return double((box & cv::Rect(0, 0, image.width, image.height)).area()) / double(box.area());
}

std::optional<cv::Rect> person_region(const CameraModel& cam, const Eigen::Vector2d& p, const PersonRegionOptions& opt) {
  const auto full = person_box(cam, p, opt);
  if (!full) return std::nullopt;
  const cv::Size img(cam.intrinsics().width_px, cam.intrinsics().height_px);
  if (visible_share(*full, img) < opt.min_visible) return std::nullopt;
  return *full & cv::Rect(0, 0, img.width, img.height);
}

std::vector<Eigen::Vector2d> local_centroids(const std::vector<Eigen::Vector2d>& xy, double r) {
  if (!(r > 0)) return xy;
  const double r2 = r * r;
  std::vector<Eigen::Vector2d> out(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) {
    Eigen::Vector2d s(0, 0);
    int n = 0;
    for (const auto& q : xy)
      if ((q - xy[i]).squaredNorm() <= r2) {
        s += q;
        ++n;
      }
    out[i] = s / double(n);
  }
  return out;
}

cv::Rect hog_window(const cv::Rect& r, double scale, double aspect, double raise) {
  const int h = std::max(1, int(std::lround(r.height * scale)));
  const int w = std::max(1, int(std::lround(h * aspect)));
  return {r.x + r.width / 2 - w / 2, r.y + r.height / 2 - h / 2 - int(std::lround(raise * h)), w, h};
}

cv::Rect snap_box(const cv::Rect& box, int snap, double aspect) {
  if (snap <= 0) return box;
  const int g = std::max(1, box.height / snap);
  cv::Rect b;
  b.x = (box.x + g / 2) / g * g;
  b.y = (box.y + g / 2) / g * g;
  b.height = std::max(g, (box.height + g / 2) / g * g);
  b.width = std::max(1, int(std::lround(b.height * aspect)));
  return b;
}

}  // namespace tagalong::tracking
