#pragma once
// 2-D point-to-line ICP for laser scans, in the spirit of Censi's PLICP.
// Hand-written rather than PCL because PCL has no 2-D point-to-line
// registration that searches correspondences in the laser's angular order;
// its point-to-plane estimator solves 6 DoF and is singular on planar scans,
// and its kd-tree set-up alone costs more than our whole match.
//
// Matching the current scan C against the reference R finds the pose of C's
// base frame in R's base frame (the motion R -> C), starting from a seed (the
// odometry increment). Each iteration: project C's points into R's angular
// order and take the exact nearest reference point (outward search with a
// lower bound, no tree), gate and trim the worst pairs, weight the
// point-to-line residuals robustly (Cauchy), take one Gauss-Newton 3-DoF step.
// The 3x3 information matrix is checked for directions it cannot see (a long
// featureless corridor): the step leaves those at the seed, i.e. odometry.
#include <cmath>
#include <string>
#include <Eigen/Core>

#include "core/pose2.hpp"
#include "mapping/scan_points.hpp"
#include "mapping/scan_score.hpp"

namespace tagalong::mapping {

struct PlIcpOptions {
  int max_iterations = 60;
  double max_corr_dist_start_m = 1.0;  // correspondence gate at the first iteration...
  double max_corr_dist_end_m = 0.25;   // ...shrinking geometrically to this
  double gate_shrink = 0.5;           // factor of the gate each time the pose settles
  double settle_trans_m = 0.02;        // step below both: settled at this gate
  double settle_rot_rad = 0.004;
  double trim_fraction = 0.1;          // worst share of gated pairs dropped...
  // ...ranked by the distance to the reference's surface (true: the
  // point-to-line residual, plus how far the point lies beyond the surface's
  // end, ScanPoints::reach_*) or by the point-to-point distance (false). The
  // point distance of a correct pair grows with the beam spacing on a wall
  // seen at a grazing angle, so ranking by it drops the far part of one
  // corridor wall more than the other's: a rotation bias that adds up scan
  // after scan (the simulated corridors drifted ~0.01 deg per scan).
  bool trim_by_surface_distance = true;
  double cauchy_min_m = 0.01;          // floor of the robust scale (scaled to 1.5 x median residual)
  double cauchy_gate_share = 0.25;     // ...and not below this share of the current gate
  double converge_trans_m = 5e-4;      // step below both: converged
  double converge_rot_rad = 5e-5;
  int min_correspondences = 20;
  double min_inlier_fraction = 0.3;    // below: the match failed (no overlap)
  double good_inlier_fraction = 0.6;   // below: try the other seed hypotheses
  // Rotations added to the seed when the first try is poor (multiple
  // hypotheses for keyframes ~20 deg apart with a poor odometry prior).
  double hypothesis_rot_step_deg = 10.0;
  int hypothesis_rot_count = 2;        // each side: +-10, +-20 deg
  bool hypothesis_early_stop = true;   // skip the farther rotations once a nearer one is good
  // A direction of the information matrix (rotation scaled by the mean point
  // distance) with eigenvalue below this share of the largest is degenerate.
  double degenerate_ratio = 0.02;
  // Correlative score (mapping/scan_score.hpp) used to choose between poses
  // ICP's own cost cannot tell apart.
  ScanScoreOptions score;
  bool hypothesis_by_score = true;      // choose among rotation hypotheses by the score (else inlier fraction)
  double degenerate_score_margin = 0.08;// >= 0: keep a degenerate match off odometry when it scores this much better
};

struct PlIcpResult {
  Pose2 motion;            // pose of the current base in the reference base frame
  bool ok = false;         // matched with enough overlap; otherwise use the seed
  bool converged = false;  // the last step fell below the convergence bounds
  bool degenerate = false; // some direction left at the seed
  int iterations = 0;
  int hypotheses_tried = 0;
  double residual_m = 0;       // RMS point-to-line distance of the inliers
  double inlier_fraction = 0;  // inliers at the final gate / valid current points
  int correspondences = 0;
  Eigen::Vector3d information_eigenvalues = Eigen::Vector3d::Zero();  // ascending, (m, m, rad*L) scaled
  Eigen::Vector3d degenerate_direction = Eigen::Vector3d::Zero();     // (x, y, theta*L), unit
  // Covariance of (x_m, y_m, theta_rad) of `motion` as least squares gives
  // it: residual_m^2 times the inverse point-to-line Hessian at the final
  // pose (Censi's estimate with the correspondences held fixed). It has the
  // right shape (large along a corridor) but not a calibrated scale: the
  // residuals are not independent (shared neighbours in the line fits) and
  // wrong pairs are not in it. mapping/odometry_fusion.hpp counts a share of it.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  // Correlative overlay (mapping/scan_score.hpp) at the seed and at
  // `motion`, when the matcher built the score (to compare rotation
  // hypotheses after a poor first try, or a corridor's two candidates);
  // NaN otherwise.
  double seed_score = NAN, match_score = NAN;
  std::string failure;     // why not ok
};

PlIcpResult match_plicp(const ScanPoints& reference, const ScanPoints& current, const Pose2& seed,
                        const PlIcpOptions& opt = {});

}  // namespace tagalong::mapping
