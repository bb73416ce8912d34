#include "experiments/tracking/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace tagalong::track {

namespace {
std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", std::abs(v) < 1e-6 ? 0.0 : v);
  return b;
}
const cv::Scalar kInk(30, 30, 30), kGrid(220, 220, 220), kBlue(180, 90, 20), kRed(40, 40, 220);
}  // namespace

cv::Mat plot_panel(const std::vector<double>& x, const std::vector<double>& y, const std::string& title,
                   const std::string& xlabel, std::optional<double> marker_x, cv::Size size) {
  cv::Mat img(size, CV_8UC3, cv::Scalar::all(255));
  const int l = 60, r = 15, t = 25, b = 35;
  const cv::Rect area(l, t, size.width - l - r, size.height - t - b);
  cv::putText(img, title, {l, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1, cv::LINE_AA);
  cv::rectangle(img, area, kInk);
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) idx.push_back(i);
  if (idx.empty()) {
    cv::putText(img, "no values", {area.x + 10, area.y + area.height / 2}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1, cv::LINE_AA);
    return img;
  }
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t c) { return x[a] < x[c]; });
  double x0 = x[idx.front()], x1 = x[idx.back()], y0 = 1e300, y1 = -1e300;
  for (auto i : idx) {
    y0 = std::min(y0, y[i]);
    y1 = std::max(y1, y[i]);
  }
  if (marker_x) {
    x0 = std::min(x0, *marker_x);
    x1 = std::max(x1, *marker_x);
  }
  if (x1 - x0 < 1e-9) x1 = x0 + 1;
  if (y1 - y0 < 1e-9) y1 = y0 + 1;
  auto px = [&](double v) { return int(std::lround(area.x + (v - x0) / (x1 - x0) * area.width)); };
  auto py = [&](double v) { return int(std::lround(area.y + area.height - (v - y0) / (y1 - y0) * area.height)); };
  for (int k = 0; k <= 4; ++k) {
    const double yv = y0 + (y1 - y0) * k / 4.0, xv = x0 + (x1 - x0) * k / 4.0;
    cv::line(img, {area.x, py(yv)}, {area.x + area.width, py(yv)}, kGrid);
    cv::putText(img, fmt(yv), {4, py(yv) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.35, kInk, 1, cv::LINE_AA);
    cv::putText(img, fmt(xv), {px(xv) - 12, area.y + area.height + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.35, kInk, 1, cv::LINE_AA);
  }
  cv::putText(img, xlabel, {area.x + area.width / 2 - 60, size.height - 5}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  if (marker_x) cv::line(img, {px(*marker_x), area.y}, {px(*marker_x), area.y + area.height}, kRed, 1);
  for (std::size_t k = 1; k < idx.size(); ++k)
    cv::line(img, {px(x[idx[k - 1]]), py(y[idx[k - 1]])}, {px(x[idx[k]]), py(y[idx[k]])}, kBlue, 1, cv::LINE_AA);
  for (auto i : idx) cv::circle(img, {px(x[i]), py(y[i])}, 2, kBlue, cv::FILLED);
  return img;
}

cv::Mat plot_values(const tracking::FrameResult& fr, const tracking::CueSet& cues, std::optional<double> target_deg) {
  std::vector<double> a, vl, vh, vc, v;
  for (const auto& p : fr.points) {
    a.push_back(-p.angle_rad * 180.0 / M_PI);  // paper: positive = right
    vl.push_back(p.VL);
    vh.push_back(p.VH);
    vc.push_back(p.VC);
    v.push_back(p.V);
  }
  const std::string xl = "view angle [deg], + right";
  std::vector<cv::Mat> panels;
  auto add = [&](bool on, const std::vector<double>& y, const std::string& name) {
    panels.push_back(on ? plot_panel(a, y, name, xl, target_deg)
                        : plot_panel({}, {}, name + " (cue not in use)", xl, std::nullopt));
  };
  add(cues.has(tracking::kL), vl, "V_L: range pattern (Fig. 13)");
  add(cues.has(tracking::kH), vh, "V_H: HOG (Fig. 15)");
  add(cues.has(tracking::kC), vc, "V_C: colour (Fig. 16)");
  add(true, v, "V: integrated (Fig. 17)");
  cv::Mat out;
  cv::vconcat(panels, out);
  return out;
}

cv::Mat plot_particles(const LaserScan& scan, const std::vector<Eigen::Vector2d>& particles, const Eigen::Vector2d& est,
                       std::optional<Eigen::Vector2d> truth, double half) {
  const int S = 600;
  cv::Mat img(S, S, CV_8UC3, cv::Scalar::all(255));
  // View centred on the estimate; x (forward) up, y (left) to the left.
  auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(int(std::lround(S / 2 - (p.y() - est.y()) / half * S / 2)),
                     int(std::lround(S / 2 - (p.x() - est.x()) / half * S / 2)));
  };
  for (int k = -4; k <= 4; ++k) {
    const double d = half * k / 4.0;
    cv::line(img, px(est + Eigen::Vector2d(d, -half)), px(est + Eigen::Vector2d(d, half)), kGrid);
    cv::line(img, px(est + Eigen::Vector2d(-half, d)), px(est + Eigen::Vector2d(half, d)), kGrid);
  }
  for (std::size_t i = 0; i < scan.size(); ++i)
    if (scan.is_valid(i)) cv::circle(img, px(scan.mount * scan.point(i)), 2, kInk, cv::FILLED);
  for (const auto& p : particles) cv::circle(img, px(p), 1, cv::Scalar(150, 150, 150), cv::FILLED);
  cv::drawMarker(img, px(est), kBlue, cv::MARKER_CROSS, 14, 2);
  if (truth) cv::drawMarker(img, px(*truth), kRed, cv::MARKER_TILTED_CROSS, 14, 2);
  cv::putText(img, "scan (black), particles (grey), estimate (blue +), truth (red x); grid " + fmt(half / 4) + " m",
              {8, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  return img;
}

}  // namespace tagalong::track
