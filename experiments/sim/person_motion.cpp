#include "experiments/sim/person_motion.hpp"

#include <algorithm>
#include <cmath>

namespace tagalong::sim {

double stride_length_m(const GaitOptions& g, double v) { return v > 0 ? g.stride_k * std::sqrt(v) : 0.0; }
double stride_frequency_hz(const GaitOptions& g, double v) { return v > 0 ? v / stride_length_m(g, v) : 0.0; }
double leg_swing_amplitude_m(const GaitOptions& g, double v) {
  // A step is half a stride; at the sensor height the legs are that far
  // apart scaled by the lever arm below the hip.
  const double lever = std::clamp((g.hip_height_m - g.sensor_height_m) / g.hip_height_m, 0.0, 1.0);
  return 0.5 * stride_length_m(g, v) * lever;
}

std::vector<Key> PersonMotion::keys_from_waypoints(const std::vector<Waypoint>& w, double start_s) {
  std::vector<Key> k;
  if (w.empty()) return k;
  double t = start_s;
  k.push_back({t, w[0].x_m, w[0].y_m});
  if (w[0].pause_s > 0) k.push_back({t += w[0].pause_s, w[0].x_m, w[0].y_m});
  for (std::size_t i = 1; i < w.size(); ++i) {
    const double d = std::hypot(w[i].x_m - w[i - 1].x_m, w[i].y_m - w[i - 1].y_m);
    t += d / std::max(w[i].speed_mps, 1e-6);
    k.push_back({t, w[i].x_m, w[i].y_m});
    if (w[i].pause_s > 0) k.push_back({t += w[i].pause_s, w[i].x_m, w[i].y_m});
  }
  return k;
}

PersonMotion::PersonMotion(std::vector<Key> keys, bool leave_at_end, GaitOptions gait)
    : keys_(std::move(keys)), leave_(leave_at_end), gait_(gait) {
  const std::size_t n = keys_.size();
  phase_at_key_.assign(n, 0.0);
  heading_at_key_.assign(n, 0.0);
  double heading = 0;
  // First heading: that of the first moving segment.
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double dx = keys_[i + 1].x_m - keys_[i].x_m, dy = keys_[i + 1].y_m - keys_[i].y_m;
    if (std::hypot(dx, dy) > 1e-9) {
      heading = std::atan2(dy, dx);
      break;
    }
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double dt = keys_[i + 1].t_s - keys_[i].t_s;
    const double dx = keys_[i + 1].x_m - keys_[i].x_m, dy = keys_[i + 1].y_m - keys_[i].y_m;
    const double d = std::hypot(dx, dy);
    if (d > 1e-9) heading = std::atan2(dy, dx);
    heading_at_key_[i] = heading;
    const double v = dt > 0 ? d / dt : 0.0;
    phase_at_key_[i + 1] = phase_at_key_[i] + 2 * M_PI * stride_frequency_hz(gait_, v) * dt;
  }
  if (n > 0) heading_at_key_[n - 1] = heading;
}

PersonPose PersonMotion::at(double t) const {
  PersonPose p;
  if (keys_.empty() || t < keys_.front().t_s) return p;
  if (leave_ && t > keys_.back().t_s) return p;
  p.exists = true;
  double v = 0;
  std::size_t i;
  if (t >= keys_.back().t_s) {
    i = keys_.size() - 1;
    p.pos_m = {keys_[i].x_m, keys_[i].y_m};
    p.heading_rad = heading_at_key_[i];
    p.gait_phase_rad = phase_at_key_[i];
  } else {
    i = std::size_t(std::upper_bound(keys_.begin(), keys_.end(), t,
                                     [](double tt, const Key& k) { return tt < k.t_s; }) -
                    keys_.begin()) - 1;
    const Key &a = keys_[i], &b = keys_[i + 1];
    const double dt = b.t_s - a.t_s;
    const double u = dt > 0 ? (t - a.t_s) / dt : 1.0;
    p.pos_m = {a.x_m + u * (b.x_m - a.x_m), a.y_m + u * (b.y_m - a.y_m)};
    if (dt > 0) p.vel_mps = {(b.x_m - a.x_m) / dt, (b.y_m - a.y_m) / dt};
    v = p.vel_mps.norm();
    p.heading_rad = heading_at_key_[i];
    p.gait_phase_rad = phase_at_key_[i] + 2 * M_PI * stride_frequency_hz(gait_, v) * (t - a.t_s);
  }
  const Eigen::Vector2d fwd(std::cos(p.heading_rad), std::sin(p.heading_rad));
  const Eigen::Vector2d left(-fwd.y(), fwd.x());
  const double swing = 0.5 * leg_swing_amplitude_m(gait_, v) * std::sin(p.gait_phase_rad);
  p.legs_m[0] = p.pos_m + 0.5 * gait_.hip_width_m * left + swing * fwd;
  p.legs_m[1] = p.pos_m - 0.5 * gait_.hip_width_m * left - swing * fwd;
  return p;
}

}  // namespace tagalong::sim
