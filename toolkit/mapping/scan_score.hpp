#pragma once
// A correlative score of how well a current scan lies on a reference scan at
// a given motion (in the spirit of Olson's correlative scan matching): the
// reference's end points are rasterised once into a lookup table holding
// exp(-d^2 / 2 sigma^2) of the distance d to the nearest reference point, and
// a pose is scored by the mean table value under the current scan's points.
// Unlike ICP's inlier fraction it needs no correspondences and rewards a
// point by how close it lies, so it can tell apart poses that ICP's cost
// cannot (two converged rotation hypotheses, or a match against odometry).
#include <cstdint>
#include <vector>
#include <Eigen/Core>

#include "core/pose2.hpp"
#include "mapping/scan_points.hpp"

namespace tagalong::mapping {

struct ScanScoreOptions {
  double resolution_m = 0.05;  // table cell
  double sigma_m = 0.05;       // width of the likelihood kernel
  double max_range_m = 15.0;   // reference points farther than this from the robot are left out
};

class ScanScoreField {
 public:
  explicit ScanScoreField(const ScanPoints& reference, const ScanScoreOptions& opt = {});
  // Mean kernel value in [0, 1] of the current scan's points moved by
  // `motion` (current base in the reference base frame).
  double score(const ScanPoints& current, const Pose2& motion) const;
  // Same over pre-rotated points (x, y in the reference frame before the
  // translation), for grid searches.
  double score_points(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& t) const;

 private:
  ScanScoreOptions opt_;
  Eigen::Vector2d origin_m_ = Eigen::Vector2d::Zero();
  int width_ = 0, height_ = 0;
  double inv_res_ = 1.0;
  std::vector<std::uint8_t> table_;
};

}  // namespace tagalong::mapping
