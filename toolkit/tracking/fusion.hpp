#pragma once
// Integration of the cues by PCA (paper section 3.5, Eq. 10-17).
#include <array>
#include <string>
#include <vector>
#include <Eigen/Core>

#include "tracking/cue_set.hpp"

namespace tagalong::tracking {

// Which principal component Eq. 17 reads: kAgreement (ours, the default) the
// component carrying the cues' agreement, kFirst the largest-eigenvalue one as
// printed (its sign chosen so its components sum to >= 0).
enum class FusionAxis { kAgreement, kFirst };
FusionAxis parse_fusion_axis(const std::string& s, const std::string& file = "", const std::string& field = "fusion_axis");

// Which points Eq. 13-16's statistics (mean, deviation, covariance) are taken
// over: kObserved (ours, the default) the points where every cue of the set
// was measured, kAll every point, unavailable values included at their
// stand-in (see fuse()).
enum class FusionStats { kObserved, kAll };
FusionStats parse_fusion_stats(const std::string& s, const std::string& file = "", const std::string& field = "fusion_stats");

// How each cue is put on a common scale before Eq. 13-17: kMoments as
// printed (Eq. 13-15, mean and deviation of the values), or kRanks (ours):
// the values are first replaced by their normal scores, Phi^-1((rank - 1/2)
// / n) with ties sharing their average rank, then standardised as printed.
// The cues are not alike in shape: H, a boosted classifier's sum of weak
// outputs, has a long upper tail (one well-framed person a few deviations
// above everything), while C is a Bhattacharyya coefficient bounded by 1 and
// L a per-beam template distance. With moments the cue with the longest tail
// decides the top of V alone; with ranks a point must rank high in the cues
// that the PCA weights, and a cue's ordering counts, not its tail.
enum class FusionScale { kMoments, kRanks };
FusionScale parse_fusion_scale(const std::string& s, const std::string& file = "", const std::string& field = "fusion_scale");

// The normal quantile (inverse standard normal CDF); +-inf at 0 and 1.
double inverse_normal_cdf(double p);
// Normal scores of x: Phi^-1((rank - 1/2) / n), ties at their average rank.
Eigen::VectorXd normal_scores(const Eigen::VectorXd& x);

struct FusionResult {
  // Per point, standardised neighbourhood sums (Eq. 13-15; 0 for cues not in
  // the set) and the integrated value V (Eq. 17).
  std::vector<double> VL, VH, VC, V;
  std::array<double, 3> coeff{0, 0, 0};  // (alpha, beta, gamma) after zeroing negatives
  double lambda = 0;                     // eigenvalue of that component
  std::size_t stat_points = 0;           // points the statistics were taken over
};

// raw[i] = (L, H, C) at point i (values of cues not in `cues` are ignored; a
// NaN marks a cue unavailable at that point, e.g. outside the camera view, and
// takes the lowest available value of that cue in the frame; with
// FusionStats::kObserved such points do not enter the statistics, see
// FusionStats). Eq. 10-12 over
// the a_i points within d_a_m (the point itself included): the paper calls
// them averaged values and a_i the number of points, so we divide the sum by
// a_i (a plain sum would favour wherever points are dense, e.g. near walls); Eq.
// 13-15 standardise by the mean and standard deviation over the points (the
// paper writes "variance"; dividing by it would not standardise, so we use the
// deviation; population statistics, 1/n); Eq. 16 is the covariance of the
// standardised values; Eq. 17 takes the principal component of the cues'
// agreement (the eigenvector with the largest share lambda_k (v_k . 1)^2 of
// the variance of the cue sum, oriented so its components sum to > 0: the
// first component unless that is a contrast between cues, see fusion.cpp)
// and its eigenvalue, zeroing negative components. A cue constant over the frame standardises to 0. With one or two
// cues the same code gives the 1x1 or 2x2 fusion.
//
// no_evidence (empty = none): no_evidence[i][c] marks the cue c at point i as
// carrying no evidence either way (H where the image shows too little of
// the person, TrackerOptions::hog_min_visible), unlike a NaN, which reads as
// the frame's lowest value (a point outside the camera, where the robot does
// not keep its target). Eq. 10-12 average a cue over the neighbours with
// evidence of it; a point with none such has none itself: it is left out of
// that cue's mean and deviation (Eq. 13-15) and out of the covariance (Eq.
// 16), and its standardised value of the cue is 0, the frame's mean.
FusionResult fuse(const std::vector<Eigen::Vector2d>& xy_m, const std::vector<std::array<double, 3>>& raw,
                  const CueSet& cues, double d_a_m, FusionAxis axis = FusionAxis::kAgreement,
                  FusionStats stats = FusionStats::kAll, FusionScale scale = FusionScale::kMoments,
                  const std::vector<std::array<bool, 3>>& no_evidence = {});

}  // namespace tagalong::tracking
