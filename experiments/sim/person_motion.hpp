#pragma once
// How a simulated person moves: a timeline of key positions (from scripted
// waypoints with speeds and pauses, or from a replayed trajectory) with linear
// motion between them, and a gait whose stride and phase follow the speed.
#include <vector>
#include <Eigen/Core>

namespace tagalong::sim {

struct Waypoint {
  double x_m = 0, y_m = 0;
  double speed_mps = 1.0;  // speed on the way to this waypoint (ignored for the first)
  double pause_s = 0;      // standing still after arriving
};

struct Key {
  double t_s, x_m, y_m;
};

struct PersonPose {
  bool exists = false;     // before its first key or after leaving, a person is absent
  Eigen::Vector2d pos_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d vel_mps = Eigen::Vector2d::Zero();
  double heading_rad = 0;
  double gait_phase_rad = 0;
  Eigen::Vector2d legs_m[2];  // leg centres at laser height
};

struct GaitOptions {
  double leg_diameter_m = 0.12;
  double hip_width_m = 0.18;    // lateral distance between leg centres
  double hip_height_m = 0.85;   // legs swing about the hip
  double sensor_height_m = 0.3; // the height at which the laser cuts the legs
  // Stride (a full gait cycle, two steps) grows with speed: S = k * sqrt(v).
  // The paper has no gait; k = 1.35 gives 1.54 m at 1.3 m/s, as in human gait data.
  double stride_k = 1.35;
};

// Stride length (m) and stride frequency (Hz) at speed v.
double stride_length_m(const GaitOptions& g, double speed_mps);
double stride_frequency_hz(const GaitOptions& g, double speed_mps);
// Peak separation of the leg centres along the walking direction at the
// sensor height (0 when standing).
double leg_swing_amplitude_m(const GaitOptions& g, double speed_mps);

class PersonMotion {
 public:
  PersonMotion() = default;
  // Keys must be in increasing time. With leave_at_end the person vanishes
  // after the last key; otherwise it stands there.
  PersonMotion(std::vector<Key> keys, bool leave_at_end, GaitOptions gait = {});
  static std::vector<Key> keys_from_waypoints(const std::vector<Waypoint>& w, double start_s);

  PersonPose at(double t_s) const;
  double start_s() const { return keys_.front().t_s; }
  double end_s() const { return keys_.back().t_s; }
  const std::vector<Key>& keys() const { return keys_; }
  const GaitOptions& gait() const { return gait_; }

 private:
  std::vector<Key> keys_;
  std::vector<double> phase_at_key_;
  std::vector<double> heading_at_key_;  // heading on the segment from key i
  bool leave_ = false;
  GaitOptions gait_;
};

}  // namespace tagalong::sim
