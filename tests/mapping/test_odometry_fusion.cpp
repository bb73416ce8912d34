#include <cmath>
#include <random>

#include <doctest/doctest.h>

#include "core/rng.hpp"
#include "mapping/odometry_fusion.hpp"
#include "mapping/plicp.hpp"
#include "experiments/mapping/made_scene.hpp"

using namespace tagalong;
using namespace tagalong::mapping;

namespace {
constexpr double kDeg = M_PI / 180.0;

// Innovations drawn from the model itself: match covariances alternate
// between a room (small, round) and a corridor (wide open along x).
std::deque<FusionSample> draw(double kappa, const Eigen::Vector3d& odo_sigma, const Eigen::Vector3d& bias, int n,
                              std::uint64_t seed) {
  Rng rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::deque<FusionSample> out;
  for (int k = 0; k < n; ++k) {
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    if (k % 2) C.diagonal() << 0.05 * 0.05, 1e-4 * 1e-4 * 4, 1e-8 * 9;  // corridor: x hardly seen
    else C.diagonal() << 1e-6, 1e-6, 1e-8;                              // room
    const Eigen::Matrix3d S = kappa * C + Eigen::Matrix3d(odo_sigma.cwiseAbs2().asDiagonal());
    const Eigen::Matrix3d L = S.llt().matrixL();
    out.push_back({bias + L * Eigen::Vector3d(N(rng), N(rng), N(rng)), C});
  }
  return out;
}
}  // namespace

TEST_CASE("fit_noise recovers the match scale, the odometry spread and its bias from innovations") {
  const double kappa = 4.0;
  const Eigen::Vector3d sigma(0.01, 0.005, 0.2 * kDeg), bias(0.0, 0.0, -0.05 * kDeg);
  const NoiseModel m = fit_noise(draw(kappa, sigma, bias, 2000, 3), 1e6);  // ~Gaussian likelihood
  REQUIRE(m.fitted);
  CHECK(m.kappa == doctest::Approx(kappa).epsilon(0.15));
  for (int i = 0; i < 3; ++i) CHECK(std::sqrt(m.odometry_var(i)) == doctest::Approx(sigma(i)).epsilon(0.1));
  CHECK(m.odometry_bias(2) == doctest::Approx(bias(2)).epsilon(0.2));
  // Heavy tails: 5 % of the innovations are wrong locks 0.5 m / 10 deg off.
  std::deque<FusionSample> s = draw(kappa, sigma, bias, 2000, 4);
  for (std::size_t k = 0; k < s.size(); k += 20) s[k].innovation += Eigen::Vector3d(0.5, -0.5, 10 * kDeg);
  const NoiseModel r = fit_noise(s, 3.0);
  REQUIRE(r.fitted);
  for (int i = 0; i < 3; ++i) CHECK(std::sqrt(r.odometry_var(i)) < 1.5 * sigma(i));
  CHECK(std::abs(r.odometry_bias(2) - bias(2)) < 0.03 * kDeg);
  // Too few samples: nothing fitted.
  CHECK_FALSE(fit_noise(draw(kappa, sigma, bias, 3, 5), 3.0).fitted);
}

TEST_CASE("fuse_with_odometry takes a corridor's unseen direction from odometry and the seen ones from the match") {
  NoiseModel m;
  m.fitted = true;
  m.kappa = 1.0;
  m.odometry_var << 0.01 * 0.01, 0.01 * 0.01, (0.5 * kDeg) * (0.5 * kDeg);
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  C.diagonal() << 1.0, 1e-3 * 1e-3, (0.01 * kDeg) * (0.01 * kDeg);  // x unseen
  const Pose2 odo(0.50, 0.00, 0.0), match(0.52, 0.01, 0.3 * kDeg);
  const FusedStep f = fuse_with_odometry(match, C, odo, m, 16.27);
  REQUIRE(f.fused);
  CHECK(f.motion.x_m == doctest::Approx(0.50).epsilon(1e-3));      // odometry's
  CHECK(f.motion.y_m == doctest::Approx(0.01).epsilon(0.02));       // the match's
  CHECK(f.motion.theta_rad == doctest::Approx(0.3 * kDeg).epsilon(0.01));
  // Hand-computed 1-D case: equal variances average.
  C.diagonal() << 0.01 * 0.01, 1e-3 * 1e-3, (0.01 * kDeg) * (0.01 * kDeg);
  const FusedStep g = fuse_with_odometry(Pose2(0.52, 0, 0), C, odo, m, 16.27);
  CHECK(g.motion.x_m == doctest::Approx(0.51).epsilon(1e-9));
  // The odometry's bias is taken off before fusing.
  m.odometry_bias << 0.02, 0, 0;
  CHECK(fuse_with_odometry(Pose2(0.52, 0, 0), C, odo, m, 16.27).motion.x_m == doctest::Approx(0.52).epsilon(1e-9));
  // Beyond the gate (a wheel slip of 0.3 m): the match alone.
  m.odometry_bias.setZero();
  const FusedStep h = fuse_with_odometry(Pose2(0.80, 0, 0), C, odo, m, 16.27);
  CHECK_FALSE(h.fused);
  CHECK(h.motion.x_m == 0.80);
  // No model yet: the match alone.
  CHECK_FALSE(fuse_with_odometry(match, C, odo, NoiseModel{}, 16.27).fused);
}

TEST_CASE("PLICP's covariance is wide along a made corridor and narrow across it") {
  const auto s = scene::corridor_scene(80.0, 3.0);
  scene::ScanSpec spec;
  spec.noise_sigma_m = 0.01;
  Rng rng(2);
  const Pose2 a(0, -0.2, 0), truth(0.3, 0.05, 2 * kDeg);
  const ScanPoints ref = prepare_scan(scene::cast_scan(s, a, spec, &rng));
  const ScanPoints cur = prepare_scan(scene::cast_scan(s, a * truth, spec, &rng));
  const PlIcpResult r = match_plicp(ref, cur, truth);
  REQUIRE(r.ok);
  REQUIRE(r.degenerate);
  // At least the ratio that flags degeneracy (information share 0.02).
  CHECK(r.covariance(0, 0) > (1.0 / PlIcpOptions{}.degenerate_ratio) * r.covariance(1, 1));
  // Across the corridor: about residual^2 / (number of points) per wall pair.
  CHECK(std::sqrt(r.covariance(1, 1)) < 0.005);
  CHECK(std::sqrt(r.covariance(1, 1)) > 1e-4);
}
