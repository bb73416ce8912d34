#include "robot/new_obstacles.hpp"

#include <iterator>
#include <opencv2/imgproc.hpp>

namespace tagalong::robot {

NewObstacleDetector::NewObstacleDetector(const OccupancyGrid& map, NewObstacleOptions opt) : map_(map), opt_(opt) {
  // OpenCV's exact Euclidean distance transform: distance of each free cell
  // to the nearest wall or unknown cell.
  cv::Mat free_mask(map.height, map.width, CV_8U);
  for (int iy = 0; iy < map.height; ++iy)
    for (int ix = 0; ix < map.width; ++ix) free_mask.at<std::uint8_t>(iy, ix) = map.at(ix, iy) == Cell::Free ? 255 : 0;
  cv::Mat dist;
  if (map.width > 0 && map.height > 0) cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  clearance_m_.assign(map.cells.size(), 0.0f);
  for (int iy = 0; iy < map.height; ++iy)
    for (int ix = 0; ix < map.width; ++ix)
      clearance_m_[map.index(ix, iy)] = float(dist.at<float>(iy, ix) * map.resolution_m);
}

std::vector<Eigen::Vector2i> NewObstacleDetector::update(const LaserScan& scan, const Pose2& robot) {
  const std::uint16_t window = std::uint16_t((1u << opt_.window_scans) - 1u);
  for (auto it = history_.begin(); it != history_.end();) {
    it->second = std::uint16_t((it->second << 1) & window);
    it = it->second ? std::next(it) : history_.erase(it);
  }
  std::vector<Eigen::Vector2i> out;
  const Pose2 sensor = robot * scan.mount;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!scan.is_valid(i) || !(scan.ranges_m[i] <= opt_.max_range_m)) continue;
    const Eigen::Vector2i c = map_.cell_of(sensor * scan.point(i));
    if (!map_.in_bounds(c.x(), c.y())) continue;
    const std::size_t k = map_.index(c.x(), c.y());
    if (map_.cells[k] != Cell::Free || clearance_m_[k] < opt_.wall_margin_m || reported_.count(k)) continue;
    std::uint16_t& h = history_[k];
    if (h & 1u) continue;  // several beams of one scan on one cell count once
    h |= 1u;
    if (__builtin_popcount(h) >= opt_.persist_scans) {
      reported_.insert(k);
      history_.erase(k);
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace tagalong::robot
