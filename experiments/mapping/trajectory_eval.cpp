#include "experiments/mapping/trajectory_eval.hpp"

#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>

namespace tagalong::eval {

RpeStats relative_pose_error(const std::vector<Pose2>& est, const std::vector<Pose2>& ref, std::size_t delta,
                             double gross_trans_m, double gross_rot_deg, const std::vector<std::uint8_t>* skip) {
  RpeStats s;
  const std::size_t n = std::min(est.size(), ref.size());
  if (delta == 0 || n <= delta) return s;
  std::size_t gross = 0;
  for (std::size_t i = 0; i + delta < n; ++i) {
    if (skip && i + delta < skip->size() && (*skip)[i + delta]) continue;
    const Pose2 e = ref[i].between(ref[i + delta]).inverse() * est[i].between(est[i + delta]);
    const double t = e.translation().norm();
    const double r = std::abs(e.theta_rad) * 180.0 / M_PI;
    if (!std::isfinite(t) || !std::isfinite(r)) continue;
    s.trans_mean_m += t;
    s.trans_rms_m += t * t;
    s.rot_mean_deg += r;
    s.rot_rms_deg += r * r;
    gross += (t > gross_trans_m || r > gross_rot_deg) ? 1 : 0;
    ++s.pairs;
  }
  if (s.pairs == 0) return s;
  const double k = double(s.pairs);
  s.trans_mean_m /= k;
  s.rot_mean_deg /= k;
  s.trans_rms_m = std::sqrt(s.trans_rms_m / k);
  s.rot_rms_deg = std::sqrt(s.rot_rms_deg / k);
  s.gross_fraction = double(gross) / k;
  return s;
}

namespace {
bool positions(const std::vector<Pose2>& est, const std::vector<Pose2>& ref, Eigen::Matrix2Xd& a, Eigen::Matrix2Xd& b) {
  const std::size_t n = std::min(est.size(), ref.size());
  a.resize(2, n);
  b.resize(2, n);
  for (std::size_t i = 0; i < n; ++i) {
    a.col(i) = est[i].translation();
    b.col(i) = ref[i].translation();
  }
  return n >= 2 && a.allFinite() && b.allFinite();
}
}  // namespace

Pose2 rigid_alignment(const std::vector<Pose2>& est, const std::vector<Pose2>& ref) {
  Eigen::Matrix2Xd a, b;
  if (!positions(est, ref, a, b)) return Pose2();
  const Eigen::Matrix3d T = Eigen::umeyama(a, b, false);
  return Pose2(T(0, 2), T(1, 2), std::atan2(T(1, 0), T(0, 0)));
}

double absolute_trajectory_error(const std::vector<Pose2>& est, const std::vector<Pose2>& ref) {
  Eigen::Matrix2Xd a, b;
  if (std::min(est.size(), ref.size()) < 2) return 0.0;
  if (!positions(est, ref, a, b)) return NAN;
  const Pose2 T = rigid_alignment(est, ref);
  double s = 0;
  for (Eigen::Index i = 0; i < a.cols(); ++i) s += (T * Eigen::Vector2d(a.col(i)) - b.col(i)).squaredNorm();
  return std::sqrt(s / double(a.cols()));
}

}  // namespace tagalong::eval
