#pragma once
// Fusing a scan match with the odometry increment by their covariances, both
// estimated from the log itself.
//
// The match's covariance comes from ICP (PlIcpResult::covariance: residual^2
// times the inverse point-to-line Hessian, Censi-style); its shape is right
// (a corridor leaves one direction wide open) but its scale is not, so it is
// multiplied by a factor `kappa`. The odometry's covariance is diagonal
// (x, y, theta of the increment), unknown per log: the simulator's wheels
// are good to 0.3 mm per step, the Radish logs' to centimetres and degrees.
// Odometry also errs systematically (a heading drift, a wheel-radius error):
// a bias b per step. All are fitted by maximum likelihood to the innovations
// nu = match - odometry of the pairs seen so far, nu ~ t(b, kappa C_k + D):
// b is the innovations' robust weighted mean (alternating with the rest),
// so the fused heading follows the odometry's short-term precision and the
// match's long-term mean (without b, the simulator's 0.01 deg per scan drift
// was trusted as truth). Pairs in rooms
// (small C_k) tell D, pairs in corridors (large C_k along the corridor) tell
// kappa. The likelihood is a Student-t, so wrong locks and wheel slips do not
// drag the fit. The fused increment is the information-weighted mean; an
// innovation beyond the chi-square gate is not fused (one of the two is
// wrong, and the match, having passed its own checks, is kept).
#include <cstddef>
#include <deque>
#include <Eigen/Core>

#include "core/pose2.hpp"

namespace tagalong::mapping {

struct FusionOptions {
  bool enabled = false;  // see configs/paper.yaml: better ATE on the Radish logs, worse simulated maps
  std::size_t min_pairs = 30;     // innovations needed before the first fit (until then: the match alone)
  std::size_t refit_every = 50;   // pairs between fits
  std::size_t window = 200;       // most recent innovations used by a fit
  double student_dof = 3.0;       // heavy tails of the innovation likelihood
  double gate_chi2 = 16.27;       // 3-DoF chi-square, 99.9 %: beyond it, not fused
};

struct NoiseModel {
  bool fitted = false;
  double kappa = 1.0;                               // match covariance scale
  Eigen::Vector3d odometry_var = Eigen::Vector3d::Ones();  // (m^2, m^2, rad^2)
  Eigen::Vector3d odometry_bias = Eigen::Vector3d::Zero(); // added to the odometry increment (m, m, rad)
};

struct FusionSample {
  Eigen::Vector3d innovation;   // match - odometry (x_m, y_m, theta_rad wrapped)
  Eigen::Matrix3d match_cov;    // unscaled match covariance
};

// Maximum-likelihood fit of kappa and the odometry variances (Nelder-Mead in
// log space). Needs at least 4 samples.
NoiseModel fit_noise(const std::deque<FusionSample>& samples, double student_dof);

struct FusedStep {
  Pose2 motion;
  bool fused = false;       // false: outside the gate (the match is returned)
  double mahalanobis2 = 0;  // of the innovation under kappa C + D
};
FusedStep fuse_with_odometry(const Pose2& match, const Eigen::Matrix3d& match_cov, const Pose2& odometry,
                             const NoiseModel& model, double gate_chi2);

// Keeps the innovations and the current fit along a trajectory (causal: the
// fit used at pair k comes from pairs before k).
class OdometryFusion {
 public:
  explicit OdometryFusion(const FusionOptions& opt = {}) : opt_(opt) {}
  // Fuses (when a model is fitted) and then records the pair's innovation.
  FusedStep step(const Pose2& match, const Eigen::Matrix3d& match_cov, const Pose2& odometry);
  const NoiseModel& model() const { return model_; }
  std::size_t fused() const { return fused_; }
  std::size_t gated() const { return gated_; }

 private:
  FusionOptions opt_;
  NoiseModel model_;
  std::deque<FusionSample> samples_;
  std::size_t since_fit_ = 0, fused_ = 0, gated_ = 0;
};

}  // namespace tagalong::mapping
