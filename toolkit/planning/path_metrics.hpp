#pragma once
// Judging a path against a grid: length, minimum clearance, and whether it
// enters a blocked cell (sampled finely, since a path through a wall corner
// is a failure however it was produced). Points in cell units (see
// gradient_path.hpp); out-of-map counts as blocked.
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "planning/free_space.hpp"

namespace tagalong::planning {

double path_length(const std::vector<Eigen::Vector2d>& pts);

class ClearanceField {
 public:
  explicit ClearanceField(const FreeMask& mask);
  // Distance from p to the nearest blocked cell (its square), exact within
  // a few cells of a wall and a lower bound further away.
  double clearance(const Eigen::Vector2d& p) const;
  // Minimum over points sampled every `step_cells` along the path.
  double min_clearance(const std::vector<Eigen::Vector2d>& pts, double step_cells = 0.05) const;
  // True if a sample every `step_cells` falls in a blocked cell or off the map.
  bool collides(const std::vector<Eigen::Vector2d>& pts, double step_cells = 0.02) const;

 private:
  FreeMask mask_;
  cv::Mat centre_dist_;  // distance of each cell centre to the nearest blocked centre (padded by one)
};

}  // namespace tagalong::planning
