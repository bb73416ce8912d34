#include "mapping/odometry_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace tagalong::mapping {
namespace {
constexpr double kDeg = M_PI / 180.0;
}

WeakDirection weak_direction(const Eigen::Matrix2d& translation_cov, double sd_ratio) {
  WeakDirection w;
  if (!translation_cov.allFinite()) return w;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(translation_cov);
  w.var_strong = es.eigenvalues()(0);
  w.var_along = es.eigenvalues()(1);
  w.strong = es.eigenvectors().col(0);
  w.along = es.eigenvectors().col(1);
  w.weak = sd_ratio > 0 && w.var_strong > 0 && w.var_along >= sd_ratio * sd_ratio * w.var_strong;
  return w;
}

Eigen::Vector3d odometry_step_sigma(const Pose2& step, const FusionOptions& opt) {
  const double d = step.translation().norm();
  const double st = opt.odometry_sigma_rel * d + opt.odometry_sigma_floor_m;
  const double sr = opt.odometry_turn_sigma_rel * std::abs(step.theta_rad) +
                    (opt.odometry_heading_sigma_deg_per_m * d + opt.odometry_heading_sigma_floor_deg) * kDeg;
  return {st, st, sr};
}

FusedStep fuse_with_odometry(const Pose2& match, const Eigen::Matrix3d& match_cov, const Pose2& odometry,
                             const Eigen::Matrix3d& odometry_cov, const FusionOptions& opt) {
  FusedStep out;
  out.motion = match;
  if (!match_cov.allFinite() || !odometry_cov.allFinite() || !(opt.match_information_scale > 0)) return out;
  const Eigen::Matrix3d C = match_cov / opt.match_information_scale;
  const Eigen::Vector2d nu(odometry.x_m - match.x_m, odometry.y_m - match.y_m);
  const Eigen::LLT<Eigen::Matrix2d> S(C.topLeftCorner<2, 2>() + odometry_cov.topLeftCorner<2, 2>());
  if (S.info() != Eigen::Success) return out;
  out.mahalanobis2 = nu.dot(S.solve(nu));
  if (!std::isfinite(out.mahalanobis2) || out.mahalanobis2 > opt.gate_chi2) {
    // Beyond the gate one of the two is wrong. A match that sees one
    // direction much worse than the other (a corridor's length, where the
    // Hessian's information comes from the walls' noisy normals, not from
    // anything that pins the length) and agrees with the odometry across it
    // slid along it: the odometry's length, the match's across. Return
    // obstacle-2 (seed 2): three such matches slid 5 cm each (sd claimed
    // 6-7 mm, odometry 1-4 mm), drawing the way back's walls a cell off
    // into the followed person's cells.
    if (opt.slide_sd_ratio > 0) {
      const WeakDirection w = weak_direction(C.topLeftCorner<2, 2>(), opt.slide_sd_ratio);
      const double across = nu.dot(w.strong);
      const double var_across = w.var_strong + w.strong.dot(odometry_cov.topLeftCorner<2, 2>() * w.strong);
      if (w.weak && across * across <= opt.gate_chi2 * var_across) {
        const Eigen::Vector2d t = match.translation() + nu.dot(w.along) * w.along;
        out.motion = Pose2(t.x(), t.y(), match.theta_rad);
        out.slid = true;
      }
    }
    if (!out.slid && opt.max_slip_fraction > 0 &&
        nu.norm() > opt.max_slip_fraction * odometry.translation().norm() + opt.max_slip_floor_m) {
      out.motion = Pose2(odometry.x_m, odometry.y_m, match.theta_rad);
      out.slid = true;
    }
    return out;
  }
  // The match's translation updated by the odometry's (Kalman gain
  // C_tt (C_tt + D)^-1); its heading is kept. Moving the heading along the
  // match's own x-heading correlation (Censi's estimate, correspondences
  // held fixed) made the simulated maps worse: walls >= 98 % in 17 of 21
  // logs against 19 with the heading kept (session 6). Covariance by the
  // Joseph form, which holds for any gain.
  Eigen::Matrix<double, 3, 2> K = Eigen::Matrix<double, 3, 2>::Zero();
  K.topRows<2>() = S.solve(C.topLeftCorner<2, 2>()).transpose();
  const Eigen::Vector3d dx = K * nu;
  out.motion = Pose2(match.x_m + dx(0), match.y_m + dx(1), match.theta_rad);
  Eigen::Matrix<double, 2, 3> H = Eigen::Matrix<double, 2, 3>::Zero();
  H.leftCols<2>().setIdentity();
  const Eigen::Matrix3d IKH = Eigen::Matrix3d::Identity() - K * H;
  out.covariance = IKH * C * IKH.transpose() + K * odometry_cov.topLeftCorner<2, 2>() * K.transpose();
  out.fused = true;
  return out;
}

void KeyframeMotionFilter::reset() {
  motion_ = Pose2();
  cov_.setZero();
}

void KeyframeMotionFilter::predict(const Pose2& from_key, const Pose2& step) {
  motion_ = from_key;
  // X' = X * u: dX'/dX = [I, R(th) J u; 0 1], J the 90-degree turn.
  const double c = std::cos(motion_.theta_rad), s = std::sin(motion_.theta_rad);
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -s * step.x_m - c * step.y_m;
  F(1, 2) = c * step.x_m - s * step.y_m;
  cov_ = F * cov_ * F.transpose();
  // The step's sd adds to the sd (systematic errors); taken as white noise
  // (variances adding), the first try let the simulator's heading drift
  // through. Translation is isotropic, so the keyframe's axes do not matter.
  const Eigen::Vector3d g = odometry_step_sigma(step, opt_);
  for (int i = 0; i < 3; ++i) cov_(i, i) += 2.0 * std::sqrt(std::max(cov_(i, i), 0.0)) * g(i) + g(i) * g(i);
  motion_ = motion_ * step;
}

FusedStep KeyframeMotionFilter::update(const Pose2& match, const Eigen::Matrix3d& match_cov) {
  FusedStep f = fuse_with_odometry(match, match_cov, motion_, cov_, opt_);
  // Not fused (one of the two is wrong): the match is kept, the predicted
  // covariance too (the wider of what is known).
  motion_ = f.motion;
  if (f.fused) cov_ = f.covariance;
  return f;
}

}  // namespace tagalong::mapping
