#include "tracking/particle_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tagalong::tracking {

void ParticleFilter::init(const Eigen::Vector2d& p, Rng& rng) {
  std::normal_distribution<double> n(0.0, opt_.init_spread_m);
  const std::size_t N = std::size_t(std::max(1, opt_.particles));
  x_.resize(N);
  w_.assign(N, 1.0 / double(N));
  for (auto& x : x_) x = p + Eigen::Vector2d(n(rng), n(rng));
  v_.setZero();
  last_ = p;
  has_last_ = true;
}

void ParticleFilter::apply_ego_motion(const Pose2& ego) {
  const Pose2 inv = ego.inverse();
  for (auto& x : x_) x = inv * x;
  const double c = std::cos(-ego.theta_rad), s = std::sin(-ego.theta_rad);
  v_ = Eigen::Vector2d(c * v_.x() - s * v_.y(), s * v_.x() + c * v_.y());
  if (has_last_) last_ = inv * last_;
}

void ParticleFilter::predict(double dt_s, Rng& rng) {
  std::normal_distribution<double> n(0.0, opt_.process_noise_m);
  const Eigen::Vector2d step = v_ * dt_s;
  for (auto& x : x_) x += step + Eigen::Vector2d(n(rng), n(rng));
}

double ParticleFilter::weight(const std::vector<Eigen::Vector2d>& pts, const std::vector<double>& V) {
  const double sigma_m = opt_.sigma_mm / 1000.0;
  const double k = 1.0 / (2.0 * sigma_m * sigma_m);
  double support = 0, total = 0;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t arg = 0;
    for (std::size_t j = 0; j < pts.size(); ++j) {
      const double d2 = (x_[i] - pts[j]).squaredNorm();
      if (d2 < best) {
        best = d2;
        arg = j;
      }
    }
    // Eq. 4 without the constant 1/sqrt(2 pi sigma), which normalisation removes.
    const double w = pts.empty() ? 0.0 : std::max(0.0, V[arg]) * std::exp(-best * k);
    w_[i] = w;
    support = std::max(support, w);
    total += w;
  }
  if (total > 0 && std::isfinite(total))
    for (auto& w : w_) w /= total;
  else
    std::fill(w_.begin(), w_.end(), 1.0 / double(std::max<std::size_t>(1, w_.size())));
  return support;
}

Eigen::Vector2d ParticleFilter::estimate(double dt_s) {
  Eigen::Vector2d c(0, 0);
  for (std::size_t i = 0; i < x_.size(); ++i) c += w_[i] * x_[i];
  if (has_last_ && dt_s > 0) {
    v_ = (1.0 - opt_.velocity_gain) * v_ + opt_.velocity_gain * (c - last_) / dt_s;
    if (v_.norm() > opt_.max_speed_mps) v_ *= opt_.max_speed_mps / v_.norm();
  }
  last_ = c;
  has_last_ = true;
  return c;
}

void ParticleFilter::resample(Rng& rng) {
  const std::size_t N = x_.size();
  if (N == 0) return;
  std::uniform_real_distribution<double> u(0.0, 1.0 / double(N));
  const double start = u(rng);
  std::vector<Eigen::Vector2d> nx(N);
  double cum = w_[0];
  std::size_t j = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const double target = start + double(i) / double(N);
    while (target > cum && j + 1 < N) cum += w_[++j];
    nx[i] = x_[j];
  }
  x_.swap(nx);
  std::fill(w_.begin(), w_.end(), 1.0 / double(N));
}

}  // namespace tagalong::tracking
