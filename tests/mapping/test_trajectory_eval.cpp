#include <cmath>

#include <doctest/doctest.h>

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
