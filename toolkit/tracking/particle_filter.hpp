#pragma once
// The particle filter of section 3.1 on the floor plane (robot base frame).
#include <cstdint>
#include <vector>
#include <Eigen/Core>

#include "core/pose2.hpp"
#include "core/rng.hpp"

namespace tagalong::tracking {

struct ParticleFilterOptions {
  int particles = 300;
  double sigma_mm = 50.0;        // sigma of Eq. 4 (paper, section 6.2)
  double init_spread_m = 0.1;    // (i): noise of the initial particles (our choice)
  // Noise added in the prediction (Eq. 3 has none; without it the cloud
  // collapses onto one point after resampling; our choice).
  double process_noise_m = 0.05;
  // Velocity estimates above this are clipped (a jump of the centroid is not
  // a walking speed; our choice).
  double max_speed_mps = 2.0;
  // Eq. 3 takes v = (x_{t-1} - x_{t-2}) / T; that difference swings with the
  // gait (the laser sees the legs, not the body centre) and feeds back into
  // the prediction, so we low-pass it: v = (1-a) v + a (x_t - x_{t-1}) / T.
  // a = 1 is the paper's rule (our choice: 0.3).
  double velocity_gain = 0.3;
};

class ParticleFilter {
 public:
  explicit ParticleFilter(const ParticleFilterOptions& opt = {}) : opt_(opt) {}
  // (i) particles around `p_m`.
  void init(const Eigen::Vector2d& p_m, Rng& rng);
  // The robot moved by `ego` (pose of the new base frame in the old one):
  // particles and velocity are re-expressed in the new frame.
  void apply_ego_motion(const Pose2& ego);
  // (ii) Eq. 3: x += v T (v from the last two estimates) plus process noise.
  void predict(double dt_s, Rng& rng);
  // (iii) Eq. 4 with D the distance to the nearest of `points_m` and V that
  // point's value (negative V counts as 0). Returns the largest unnormalised
  // weight exp(-D^2 / 2 sigma^2) * V, the filter's support; weights are then
  // normalised (uniform when all are 0).
  double weight(const std::vector<Eigen::Vector2d>& points_m, const std::vector<double>& V);
  // (iv) weighted centroid; also updates the velocity estimate.
  Eigen::Vector2d estimate(double dt_s);
  // (v) systematic resampling (one uniform draw, N evenly spaced pointers):
  // low variance and O(N), our choice for "selected by weight".
  void resample(Rng& rng);

  const std::vector<Eigen::Vector2d>& particles() const { return x_; }
  const std::vector<double>& weights() const { return w_; }
  Eigen::Vector2d velocity_mps() const { return v_; }
  bool initialised() const { return !x_.empty(); }
  const ParticleFilterOptions& options() const { return opt_; }

 private:
  ParticleFilterOptions opt_;
  std::vector<Eigen::Vector2d> x_;
  std::vector<double> w_;
  Eigen::Vector2d v_{0, 0};
  Eigen::Vector2d last_{0, 0};
  bool has_last_ = false;
};

}  // namespace tagalong::tracking
