#include <cmath>
#include <random>

#include <doctest/doctest.h>

#include "core/rng.hpp"
#include "experiments/mapping/trajectory_eval.hpp"

using namespace tagalong;

TEST_CASE("RPE and ATE of hand-made trajectories") {
  // Reference: straight along x at 1 m per step. Estimate: 0.9 m per step and
  // rotated/shifted as a whole (which ATE's alignment must absorb).
  std::vector<Pose2> ref, est, moved;
  const Pose2 off(3.0, -2.0, 0.7);
  for (int i = 0; i < 11; ++i) {
    ref.emplace_back(i * 1.0, 0.0, 0.0);
    est.emplace_back(i * 0.9, 0.0, 0.0);
    moved.push_back(off * ref.back());
  }
  const auto r1 = eval::relative_pose_error(est, ref, 1);
  CHECK(r1.pairs == 10);
  CHECK(r1.trans_mean_m == doctest::Approx(0.1));
  CHECK(r1.trans_rms_m == doctest::Approx(0.1));
  CHECK(r1.rot_mean_deg == doctest::Approx(0.0));
  CHECK(r1.gross_fraction == doctest::Approx(0.0));
  const auto r10 = eval::relative_pose_error(est, ref, 10);
  CHECK(r10.pairs == 1);
  CHECK(r10.trans_mean_m == doctest::Approx(1.0));
  CHECK(r10.gross_fraction == doctest::Approx(1.0));
  // A rigidly moved copy has no error at all.
  CHECK(eval::absolute_trajectory_error(moved, ref) == doctest::Approx(0.0).epsilon(1e-9));
  CHECK(eval::relative_pose_error(moved, ref, 1).trans_mean_m == doctest::Approx(0.0).epsilon(1e-9));
  // Shrunk by 0.9 about the best alignment: positions off by 0.1*(i-5).
  const double expect = std::sqrt((2 * (1 + 4 + 9 + 16 + 25)) * 0.01 / 11.0);
  CHECK(eval::absolute_trajectory_error(est, ref) == doctest::Approx(expect).epsilon(1e-6));
  // A heading error of 6 deg in one step is gross.
  est = ref;
  for (std::size_t i = 5; i < est.size(); ++i) est[i] = ref[i] * Pose2(0, 0, 6 * M_PI / 180);
  const auto g = eval::relative_pose_error(est, ref, 1);
  CHECK(g.gross_fraction == doctest::Approx(0.1));
  CHECK(g.rot_mean_deg == doctest::Approx(0.6));
  CHECK(eval::relative_pose_error({}, {}, 1).pairs == 0);
}

TEST_CASE("The reference's own heading jitter is recovered from the error series alone") {
  // Truth: a wandering path. Reference = truth with independent heading
  // jitter 0.2 deg per pose; estimate = truth's increments with their own
  // independent rotation error 0.3 deg per pair.
  constexpr double kDeg = M_PI / 180.0;
  Rng rng(7);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<Pose2> truth{Pose2()}, ref, est{Pose2()};
  const int n = 20000;
  for (int k = 1; k < n; ++k) truth.push_back(truth.back() * Pose2(0.5, 0.0, 3.0 * kDeg * std::sin(0.01 * k)));
  for (int k = 0; k < n; ++k) ref.push_back(truth[k] * Pose2(0, 0, 0.2 * kDeg * N(rng)));
  for (int k = 1; k < n; ++k)
    est.push_back(est.back() * truth[k - 1].between(truth[k]) * Pose2(0, 0, 0.3 * kDeg * N(rng)));
  const auto j = eval::reference_rotation_jitter(est, ref);
  CHECK(j.pairs == std::size_t(n - 1));
  CHECK(j.sigma_deg == doctest::Approx(0.2).epsilon(0.05));
  CHECK(j.own_sd_deg == doctest::Approx(0.3).epsilon(0.05));
  CHECK(j.floor_mean_deg == doctest::Approx(2.0 * j.sigma_deg / std::sqrt(M_PI)));
  // The floor is what a perfect estimate scores: RPE1 rotation mean of the truth itself.
  const auto perfect = eval::relative_pose_error(truth, ref, 1);
  CHECK(perfect.rot_mean_deg == doctest::Approx(2.0 * 0.2 / std::sqrt(M_PI)).epsilon(0.05));
  // Zero cases: the moments' sampling error (~var / sqrt(n), 5e-4 deg^2 here)
  // leaves a square root of up to ~0.04 deg.
  CHECK(eval::reference_rotation_jitter(truth, ref).own_sd_deg < 0.06);
  // The jitter given (as dead reckoning's for a matcher): own sd with it.
  CHECK(eval::reference_rotation_jitter(est, ref, 0.2).own_sd_deg == doctest::Approx(0.3).epsilon(0.05));
  CHECK(eval::reference_rotation_jitter(est, ref, 0.0).own_sd_deg == doctest::Approx(std::sqrt(0.09 + 2 * 0.04)).epsilon(0.05));
  // A jitter-free reference: sigma ~0.
  CHECK(eval::reference_rotation_jitter(est, truth).sigma_deg < 0.06);
}
