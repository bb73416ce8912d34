#pragma once
// Fusing each scan match with odometry by the information each carries.
//
// The match's information is its own: the Hessian of the point-to-line cost
// at the final pose over the squared residual (PlIcpResult::covariance is its
// inverse), large across a corridor's walls, small along them. The residuals
// are not independent (neighbouring points share line fits), so only a
// share `match_information_scale` of it counts, a constant measured once
// (configs/paper.yaml), not fitted per log.
//
// The odometry's covariance follows the wheels' error model: each step's
// translation errs by a share of its length, its heading by a share of its
// turn plus a share per metre and a floor per step; the errors are
// systematic as much as random (a wheel-radius error, a constant heading
// drift), so each step adds to the standard deviation, not to the variance.
//
// A Kalman filter of the motion keyframe -> scan: reset at each keyframe
// (the motion is exactly zero there), predicted by each odometry step from
// the last estimate, updated by the match. Only the odometry's translation
// is fused: its heading error is a drift of one sign that every keyframe
// would take a share of, while the scans see heading whenever they see a
// wall; the heading error still widens the translation covariance through
// the prediction. The fused heading is the match's. Where the match is unconstrained (along a corridor) the
// motion follows odometry, where it sees well it keeps the match. An
// innovation beyond the chi-square gate is not fused (one of the two is
// wrong; the match, having passed its own checks, is kept, unless it slid
// along the direction it sees worst: see slide_sd_ratio).
#include <Eigen/Core>

#include "core/pose2.hpp"

namespace tagalong::mapping {

struct FusionOptions {
  bool enabled = true;
  double odometry_sigma_rel = 0.02;               // translation sd per step: this share of its length...
  double odometry_sigma_floor_m = 1e-4;           // ...plus this
  double odometry_turn_sigma_rel = 0.02;          // heading sd per step: this share of its turn...
  double odometry_heading_sigma_deg_per_m = 0.1;  // ...plus this per metre driven...
  double odometry_heading_sigma_floor_deg = 0.02; // ...plus this
  double match_information_scale = 0.3;           // share of the Hessian's information that counts
  double gate_chi2 = 13.82;                       // 2-DoF chi-square 99.9 % (translation)
  // Beyond the gate, a match whose translation sd along its weakest
  // direction is at least this many times its sd across, and that agrees
  // with the odometry across (within the gate), slid: the odometry's
  // component along the weak direction is taken. 0: off (the match alone).
  double slide_sd_ratio = 1.5;
  // Beyond the gate and no slide, a match whose translation lies more than
  // max_slip_fraction x the odometry's distance from the keyframe plus
  // max_slip_floor_m from the odometry's implies a wheel slip the wheels do
  // not make (an aliased lock: lookalike-11, seed 6, scan 244: 13.75 cm on
  // 13.6 cm driven): the odometry's translation is taken, the match's
  // heading kept. 0: off (the match alone).
  double max_slip_fraction = 0.75;
  double max_slip_floor_m = 0.01;
};

// The directions a match's translation covariance (its top-left 2x2) sees
// best and worst, and whether the worst is seen at least `sd_ratio` times
// worse (in sd) than the best: a corridor's length (FusionOptions::slide_sd_ratio).
struct WeakDirection {
  bool weak = false;
  Eigen::Vector2d strong = Eigen::Vector2d::UnitX(), along = Eigen::Vector2d::UnitY();  // unit vectors
  double var_strong = 0, var_along = 0;
};
WeakDirection weak_direction(const Eigen::Matrix2d& translation_cov, double sd_ratio);

// Standard deviations of (x_m, y_m, theta_rad) of one odometry step.
Eigen::Vector3d odometry_step_sigma(const Pose2& step, const FusionOptions& opt);

struct FusedStep {
  Pose2 motion;
  bool fused = false;       // false: outside the gate or no usable covariance (the match is returned)
  bool slid = false;        // outside the gate, along the match's weak direction: odometry there (slide_sd_ratio),
                            // or everywhere when the match implies an implausible slip (max_slip_fraction)
  double mahalanobis2 = 0;  // of the translation innovation under both covariances
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Constant(NAN);  // of the fused motion (when fused)
};
// The match (covariance `match_cov` as PlIcpResult gives it, before
// match_information_scale) updated by the odometry's translation
// (`odometry`, covariance `odometry_cov`, only its translation block used).
FusedStep fuse_with_odometry(const Pose2& match, const Eigen::Matrix3d& match_cov, const Pose2& odometry,
                             const Eigen::Matrix3d& odometry_cov, const FusionOptions& opt);

class KeyframeMotionFilter {
 public:
  explicit KeyframeMotionFilter(const FusionOptions& opt = {}) : opt_(opt) {}
  // At a new keyframe.
  void reset();
  // One odometry step from `from_key` (our estimate of the motion keyframe
  // -> previous scan; the filter's own, unless a rule outside it overrode
  // it): the motion becomes from_key * step.
  void predict(const Pose2& from_key, const Pose2& step);
  // The match of this scan against the keyframe: returns the fused motion
  // (the match itself when not fused, keeping the predicted covariance) and
  // continues from it.
  FusedStep update(const Pose2& match, const Eigen::Matrix3d& match_cov);
  const Pose2& motion() const { return motion_; }
  const Eigen::Matrix3d& covariance() const { return cov_; }

 private:
  FusionOptions opt_;
  Pose2 motion_;
  Eigen::Matrix3d cov_ = Eigen::Matrix3d::Zero();
};

}  // namespace tagalong::mapping
