#include "experiments/mapping/map_builder.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "io/map_io.hpp"
#include "experiments/mapping/removal_check.hpp"
#include "mapping/grid_crop.hpp"
#include "mapping/log_odds_map.hpp"

namespace tagalong {
namespace fs = std::filesystem;

void write_map_with_trajectory(const OccupancyGrid& g, const std::vector<Pose2>& poses, const std::string& path) {
  // Upscale small maps so the trajectory line is visible.
  const int scale = std::max(1, 800 / std::max(1, std::max(g.width, g.height)));
  cv::Mat img(g.height * scale, g.width * scale, CV_8UC3);
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      const Cell c = g.at(ix, iy);
      const cv::Vec3b col = c == Cell::Occupied ? cv::Vec3b(0, 0, 0)
                            : c == Cell::Free   ? cv::Vec3b(255, 255, 255)
                                                : cv::Vec3b(205, 205, 205);
      cv::rectangle(img, cv::Rect(ix * scale, (g.height - 1 - iy) * scale, scale, scale), cv::Scalar(col), cv::FILLED);
    }
  auto px = [&](const Pose2& p) {
    const Eigen::Vector2d q = (p.translation() - g.origin_m) / g.resolution_m * scale;
    return cv::Point(int(q.x()), int(g.height * scale - q.y()));
  };
  for (std::size_t k = 1; k < poses.size(); ++k)
    cv::line(img, px(poses[k - 1]), px(poses[k]), cv::Scalar(0, 0, 255), std::max(1, scale / 2), cv::LINE_AA);
  if (!poses.empty()) {
    cv::circle(img, px(poses.front()), 4 + scale, cv::Scalar(0, 160, 0), cv::FILLED);   // start
    cv::circle(img, px(poses.back()), 4 + scale, cv::Scalar(255, 0, 0), cv::FILLED);    // end
  }
  if (!cv::imwrite(path, img)) throw RuntimeError(path + ": cannot write the picture");
}

MapRun run_mapping(const Log& log, const mapping::MappingOptions& opt, mapping::Matcher matcher,
                   const std::string& out_dir) {
  MapRun run;
  run.trajectory = mapping::build_trajectory(log, matcher, opt, [&log](std::size_t k) { return eval::tracked_people_at(log, k); });
  mapping::LogOddsMap grid = mapping::LogOddsMap::for_trajectory(run.trajectory.poses, opt.grid);
  for (std::size_t k = 0; k < log.scans.size(); ++k)
    run.scans_used += grid.integrate(log.scans[k], run.trajectory.poses[k], eval::tracked_people_at(log, k)) > 0 ? 1 : 0;
  run.moving_cells = grid.moving_cells();
  run.occupied_raw = grid.raw_map().count(Cell::Occupied);
  run.static_map = mapping::crop_to_known(grid.static_map());
  if (out_dir.empty()) return run;
  fs::create_directories(out_dir);
  const fs::path d(out_dir);
  run.png = (d / "static_map.png").string();
  run.yaml = (d / "map.yaml").string();
  run.trajectory_csv = (d / "trajectory.csv").string();
  run.picture = (d / "map_trajectory.png").string();
  io::write_map_png(run.static_map, run.png);
  io::write_map_server(run.static_map, run.yaml);
  write_map_with_trajectory(run.static_map, run.trajectory.poses, run.picture);
  std::ofstream csv(run.trajectory_csv);
  csv.precision(10);
  const bool ref = log.reference_poses.size() == log.scans.size();
  csv << "scan,stamp_s,x_m,y_m,theta_rad" << (ref ? ",ref_x_m,ref_y_m,ref_theta_rad" : "") << "\n";
  for (std::size_t k = 0; k < run.trajectory.poses.size(); ++k) {
    const Pose2& p = run.trajectory.poses[k];
    csv << k << "," << log.scans[k].stamp_s << "," << p.x_m << "," << p.y_m << "," << p.theta_rad;
    if (ref) csv << "," << log.reference_poses[k].x_m << "," << log.reference_poses[k].y_m << ","
                 << log.reference_poses[k].theta_rad;
    csv << "\n";
  }
  if (!csv) throw RuntimeError(run.trajectory_csv + ": cannot write");
  return run;
}

}  // namespace tagalong
