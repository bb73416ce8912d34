#pragma once
// Trajectory errors against a reference (the corrected Radish poses):
// relative pose error over scan pairs `delta` apart and absolute trajectory
// error after the best rigid 2-D alignment.
#include <cstdint>
#include <vector>

#include "core/pose2.hpp"

namespace tagalong::eval {

struct RpeStats {
  std::size_t pairs = 0;
  double trans_mean_m = 0, trans_rms_m = 0;
  double rot_mean_deg = 0, rot_rms_deg = 0;
  double gross_fraction = 0;  // pairs with an error over the gross bounds
};

// A pair's error is gross beyond these (the bounds against the reference).
constexpr double kGrossTransM = 0.2, kGrossRotDeg = 5.0;

// Pairs (i, i+delta) over the common length; the error of pair i is
// (ref_i^-1 ref_{i+delta})^-1 (est_i^-1 est_{i+delta}). Pairs whose end
// index j has skip[j] set are left out.
RpeStats relative_pose_error(const std::vector<Pose2>& est, const std::vector<Pose2>& ref, std::size_t delta,
                             double gross_trans_m = kGrossTransM, double gross_rot_deg = kGrossRotDeg,
                             const std::vector<std::uint8_t>* skip = nullptr);
// How much of RPE1's rotation error is the reference's own jitter. If the
// reference's heading at scan k is off by n_k (independent, sd sigma) and the
// estimate's relative rotations by m_k (independent of n, uncorrelated from
// pair to pair), the consecutive-pair error d_k = m_k - (n_k - n_{k-1}) has
// lag-1 covariance -sigma^2 and variance var(m) + 2 sigma^2: both are
// recovered from the error series alone. Pairs beyond kGrossRotDeg are left
// out (they would dominate the moments). A matcher's errors are not
// uncorrelated (each scan's own noise enters two consecutive matches, with
// opposite signs), which adds to the lag-1 covariance, and a bias that
// persists over pairs subtracts from it: sigma is as good as that holds.
// `known_sigma_deg` >= 0 takes a sigma found on another method's series for
// own_sd_deg.
struct ReferenceJitter {
  std::size_t pairs = 0;
  double sigma_deg = 0;       // the reference's per-pose heading jitter, sqrt(max(0, -lag-1 covariance))
  double own_sd_deg = 0;      // the estimate's own rotation error sd, sqrt(max(0, var(d) - 2 sigma^2))
  double floor_mean_deg = 0;  // RPE1 rotation mean of a perfect estimate: E|n_k - n_{k-1}| = 2 sigma / sqrt(pi)
};
ReferenceJitter reference_rotation_jitter(const std::vector<Pose2>& est, const std::vector<Pose2>& ref,
                                          double known_sigma_deg = -1);

// The rigid motion T (Umeyama, no scale) that best maps est's positions
// onto ref's: T * est_i ~ ref_i; identity for fewer than 2 poses.
Pose2 rigid_alignment(const std::vector<Pose2>& est, const std::vector<Pose2>& ref);
// RMS position error after aligning est to ref by a rigid motion (Umeyama,
// no scale); 0 for fewer than 2 poses.
double absolute_trajectory_error(const std::vector<Pose2>& est, const std::vector<Pose2>& ref);

}  // namespace tagalong::eval
