#pragma once
// The leg cue on real laser data: detections against labelled legs
// (a detection matches an unmatched labelled leg within match_radius_m).
#include <string>
#include <vector>
#include <Eigen/Core>

#include "core/laser_scan.hpp"
#include "laser/leg_templates.hpp"

namespace tagalong::legs {

struct Scored {
  Eigen::Vector2d xy_m;
  double score = 0;
};

// Baseline: the scan cut into segments at range jumps over jump_m; a segment
// whose end points are 0.05-0.25 m apart and that lies nearer than both its
// neighbours (a local range minimum) is a leg at its mean point pushed back by
// a leg radius; score = the smaller of its two depth steps (clipped to 0.7 m).
std::vector<Scored> baseline_legs(const LaserScan& scan, double jump_m = 0.1);

struct MethodResult {
  std::string name;
  std::size_t scans = 0, labels = 0, detections = 0;
  double precision = 0, recall = 0, ap = 0, threshold = 0;  // at the best-F1 threshold
};

// Greedy matching per scan in score order; AP is the area under the
// precision-recall curve with precision made monotone (VOC all-points).
MethodResult evaluate(const std::string& name, const std::vector<std::vector<Scored>>& detections,
                      const std::vector<std::vector<Eigen::Vector2d>>& labels, double match_radius_m);

// Area under the ROC curve of a score between positives and negatives (the
// Mann-Whitney statistic: the chance that a random positive outscores a random
// negative, ties counting half); NaN when either side is empty.
double auc(std::vector<double> positives, std::vector<double> negatives);

// L (Eq. 5-7) as a per-point leg score, apart from the detector's placement
// and suppression: representative points within max_range_m, within
// on_leg_m of a labelled leg centre (the leg's surface: legs are ~0.06 m in
// radius) against those farther than off_leg_m from every label.
struct PointScores {
  std::vector<double> on_leg, off_leg;
};
void add_point_scores(const LaserScan& scan, const std::vector<Eigen::Vector2d>& labels,
                      const laser::LegTemplateMatcher& matcher, PointScores& out, double on_leg_m = 0.08,
                      double off_leg_m = 0.3, double max_range_m = 8.0);

}  // namespace tagalong::legs
