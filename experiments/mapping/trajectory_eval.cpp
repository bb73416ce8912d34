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

ReferenceJitter reference_rotation_jitter(const std::vector<Pose2>& est, const std::vector<Pose2>& ref,
                                          double known_sigma_deg) {
  ReferenceJitter j;
  const std::size_t n = std::min(est.size(), ref.size());
  const double gross = kGrossRotDeg * M_PI / 180.0;
  std::vector<double> d(n, NAN);  // d[i]: rotation error of pair (i-1, i)
  for (std::size_t i = 1; i < n; ++i) {
    const double e = wrap_angle(est[i - 1].between(est[i]).theta_rad - ref[i - 1].between(ref[i]).theta_rad);
    if (std::isfinite(e) && std::abs(e) <= gross) d[i] = e;
  }
  double s = 0, s2 = 0;
  std::size_t m = 0;
  for (const double e : d)
    if (std::isfinite(e)) s += e, s2 += e * e, ++m;
  if (m < 3) return j;
  const double mu = s / double(m), var = s2 / double(m) - mu * mu;
  double c1 = 0;
  std::size_t m1 = 0;
  for (std::size_t i = 2; i < n; ++i)
    if (std::isfinite(d[i]) && std::isfinite(d[i - 1])) c1 += (d[i] - mu) * (d[i - 1] - mu), ++m1;
  if (m1 == 0) return j;
  c1 /= double(m1);
  const double sigma2 = std::max(0.0, -c1);
  j.pairs = m;
  j.sigma_deg = std::sqrt(sigma2) * 180.0 / M_PI;
  const double s_own2 = known_sigma_deg >= 0 ? std::pow(known_sigma_deg * M_PI / 180.0, 2) : sigma2;
  j.own_sd_deg = std::sqrt(std::max(0.0, var - 2.0 * s_own2)) * 180.0 / M_PI;
  j.floor_mean_deg = 2.0 * j.sigma_deg / std::sqrt(M_PI);
  return j;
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
