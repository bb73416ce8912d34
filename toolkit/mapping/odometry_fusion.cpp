#include "mapping/odometry_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <vector>
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <opencv2/core/optim.hpp>

namespace tagalong::mapping {
namespace {

Eigen::Vector3d innovation_of(const Pose2& match, const Pose2& odometry) {
  return {match.x_m - odometry.x_m, match.y_m - odometry.y_m, wrap_angle(match.theta_rad - odometry.theta_rad)};
}

// Negative Student-t log likelihood of the samples under parameters
// p = (log kappa, log var_x, log var_y, log var_theta).
class NoiseLikelihood : public cv::MinProblemSolver::Function {
 public:
  NoiseLikelihood(const std::deque<FusionSample>& s, double dof, const Eigen::Vector3d& bias)
      : s_(s), dof_(dof), b_(bias) {}
  int getDims() const override { return 4; }
  double calc(const double* p) const override {
    for (int i = 0; i < 4; ++i)
      if (!(std::abs(p[i]) < 80)) return 1e300;
    const double kappa = std::exp(p[0]);
    const Eigen::Vector3d d(std::exp(p[1]), std::exp(p[2]), std::exp(p[3]));
    double nll = 0;
    for (const auto& x : s_) {
      Eigen::Matrix3d S = kappa * x.match_cov;
      S.diagonal() += d;
      const Eigen::LLT<Eigen::Matrix3d> llt(S);
      if (llt.info() != Eigen::Success) return 1e300;
      const Eigen::Vector3d nu = x.innovation - b_;
      const double m = nu.dot(llt.solve(nu));
      const Eigen::Matrix3d& L = llt.matrixLLT();
      const double logdet = 2.0 * (std::log(L(0, 0)) + std::log(L(1, 1)) + std::log(L(2, 2)));
      nll += 0.5 * logdet + 0.5 * (dof_ + 3.0) * std::log1p(m / dof_);
    }
    return nll;
  }

 private:
  const std::deque<FusionSample>& s_;
  double dof_;
  Eigen::Vector3d b_;
};

// Student-t weighted mean of the innovations under the model (one EM step
// for the location).
Eigen::Vector3d weighted_bias(const std::deque<FusionSample>& samples, const NoiseModel& m, double dof) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (const auto& x : samples) {
    Eigen::Matrix3d S = m.kappa * x.match_cov;
    S.diagonal() += m.odometry_var;
    const Eigen::Matrix3d W = S.inverse();
    const Eigen::Vector3d nu = x.innovation - m.odometry_bias;
    const double w = (dof + 3.0) / (dof + nu.dot(W * nu));
    A += w * W;
    r += w * W * x.innovation;
  }
  const Eigen::Vector3d b = A.ldlt().solve(r);
  return b.allFinite() ? b : m.odometry_bias;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

NoiseModel fit_noise(const std::deque<FusionSample>& samples, double student_dof) {
  NoiseModel m;
  if (samples.size() < 4) return m;
  // Start: kappa 1, odometry variances from the innovations' median squares
  // (robust), floored so that the log stays finite.
  std::vector<double> sq[3];
  for (const auto& s : samples)
    for (int i = 0; i < 3; ++i) sq[i].push_back(s.innovation(i) * s.innovation(i));
  cv::Mat x0(1, 4, CV_64F), step(1, 4, CV_64F);
  x0.at<double>(0) = 0.0;
  for (int i = 0; i < 3; ++i) x0.at<double>(i + 1) = std::log(std::max(median(sq[i]), 1e-14));
  step.setTo(2.0);  // e^2: the simplex spans a factor ~7 in each variance
  cv::Ptr<cv::DownhillSolver> solver = cv::DownhillSolver::create();
  solver->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 150, 1e-4));
  cv::Mat x = x0.clone();
  // Alternate: the spread given the bias (Nelder-Mead, restarted from the
  // last optimum), the bias given the spread (weighted mean).
  for (int round = 0; round < 3; ++round) {
    solver->setFunction(cv::makePtr<NoiseLikelihood>(samples, student_dof, m.odometry_bias));
    solver->setInitStep(round == 0 ? step : step * 0.5);
    solver->minimize(x);
    m.kappa = std::exp(x.at<double>(0));
    for (int i = 0; i < 3; ++i) m.odometry_var(i) = std::exp(x.at<double>(i + 1));
    if (round < 2) m.odometry_bias = weighted_bias(samples, m, student_dof);
  }
  m.fitted = std::isfinite(m.kappa) && m.odometry_var.allFinite() && m.kappa > 0 && (m.odometry_var.array() > 0).all();
  return m;
}

FusedStep fuse_with_odometry(const Pose2& match, const Eigen::Matrix3d& match_cov, const Pose2& odometry,
                             const NoiseModel& model, double gate_chi2) {
  FusedStep out;
  out.motion = match;
  if (!model.fitted || !match_cov.allFinite()) return out;
  const Eigen::Vector3d nu = innovation_of(match, odometry) - model.odometry_bias;
  const Eigen::Matrix3d C = model.kappa * match_cov;
  const Eigen::Matrix3d D = model.odometry_var.asDiagonal();
  const Eigen::LLT<Eigen::Matrix3d> S(C + D);
  if (S.info() != Eigen::Success) return out;
  out.mahalanobis2 = nu.dot(S.solve(nu));
  if (!(out.mahalanobis2 <= gate_chi2)) return out;
  // Information-weighted mean, written as a Kalman update from the match:
  // x = match - C (C + D)^-1 nu  (C huge along a corridor: odometry there).
  const Eigen::Vector3d x = Eigen::Vector3d(match.x_m, match.y_m, match.theta_rad) - C * S.solve(nu);
  out.motion = Pose2(x(0), x(1), wrap_angle(x(2)));
  out.fused = true;
  return out;
}

FusedStep OdometryFusion::step(const Pose2& match, const Eigen::Matrix3d& match_cov, const Pose2& odometry) {
  FusedStep r;
  r.motion = match;
  if (!opt_.enabled || !match_cov.allFinite()) return r;
  r = fuse_with_odometry(match, match_cov, odometry, model_, opt_.gate_chi2);
  if (r.fused) ++fused_;
  else if (model_.fitted) ++gated_;
  samples_.push_back({innovation_of(match, odometry), match_cov});
  while (samples_.size() > opt_.window) samples_.pop_front();
  ++since_fit_;
  if (samples_.size() >= opt_.min_pairs && (!model_.fitted || since_fit_ >= opt_.refit_every)) {
    const NoiseModel m = fit_noise(samples_, opt_.student_dof);
    if (m.fitted) model_ = m;
    since_fit_ = 0;
  }
  return r;
}

}  // namespace tagalong::mapping
