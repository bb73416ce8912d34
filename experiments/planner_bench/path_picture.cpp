#include "experiments/planner_bench/path_picture.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"

namespace tagalong {

void write_path_picture(const OccupancyGrid& grid, const planning::LogPotential& pot,
                        const std::vector<PlannerRun>& runs, const std::string& png_path) {
  const int w = grid.width, h = grid.height;
  if (w == 0 || h == 0) throw InputError(png_path, "", "cannot draw an empty map");
  const int scale = std::max(1, 1024 / std::max(w, h));
  // U spans 0 .. thousands on mazes: colour by log(1 + U) so that both the
  // goal's surroundings and the far end show structure.
  double umax = 0;
  for (double u : pot.u)
    if (u < planning::kInf) umax = std::max(umax, u);
  cv::Mat grey(h, w, CV_8U, cv::Scalar(0));
  for (int iy = 0; iy < h; ++iy)
    for (int ix = 0; ix < w; ++ix) {
      const double u = pot.at(ix, iy);
      if (u < planning::kInf) grey.at<std::uint8_t>(h - 1 - iy, ix) = std::uint8_t(255 * std::log1p(u) / std::log1p(std::max(umax, 1e-9)));
    }
  cv::Mat heat;
  cv::applyColorMap(grey, heat, cv::COLORMAP_VIRIDIS);
  for (int iy = 0; iy < h; ++iy)
    for (int ix = 0; ix < w; ++ix)
      if (!(pot.at(ix, iy) < planning::kInf))
        heat.at<cv::Vec3b>(h - 1 - iy, ix) =
            grid.at(ix, iy) == Cell::Free ? cv::Vec3b(110, 110, 110) : cv::Vec3b(0, 0, 0);
  cv::Mat img;
  cv::resize(heat, img, cv::Size(w * scale, h * scale), 0, 0, cv::INTER_NEAREST);
  const cv::Scalar colours[] = {{255, 255, 255}, {0, 0, 255},   {0, 165, 255}, {0, 255, 255},
                                {255, 0, 255},   {255, 128, 0}, {0, 255, 0},   {203, 192, 255}};
  auto px = [&](const Eigen::Vector2d& p_m) {
    const Eigen::Vector2d c = (p_m - grid.origin_m) / grid.resolution_m;
    return cv::Point(int(std::lround(c.x() * scale)), int(std::lround((h - c.y()) * scale)));
  };
  int k = 0;
  for (const auto& r : runs) {
    const cv::Scalar col = colours[k % 8];
    std::vector<cv::Point> pts;
    for (const auto& p : r.path_m) pts.push_back(px(p));
    if (pts.size() >= 2) cv::polylines(img, pts, false, col, r.planner == "laplace" ? 3 : 2, cv::LINE_AA);
    const std::string label = r.planner + (r.success ? "" : " (failed)");
    const cv::Point at(10, 24 + 22 * k);
    cv::rectangle(img, at + cv::Point(-4, -17), at + cv::Point(230, 5), cv::Scalar(0, 0, 0), cv::FILLED);
    cv::putText(img, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.6, col, 2, cv::LINE_AA);
    ++k;
  }
  if (!cv::imwrite(png_path, img)) throw RuntimeError("cannot write " + png_path);
}

}  // namespace tagalong
