#include "control/unicycle.hpp"

#include <cmath>

namespace tagalong::control {

Pose2 drive_arc(const Pose2& p, double v, double w, double dt) {
  const double th = p.theta_rad;
  if (std::abs(w) < 1e-9) return Pose2(p.x_m + v * dt * std::cos(th), p.y_m + v * dt * std::sin(th), th);
  const double r = v / w, th1 = th + w * dt;
  return Pose2(p.x_m + r * (std::sin(th1) - std::sin(th)), p.y_m - r * (std::cos(th1) - std::cos(th)), wrap_angle(th1));
}

}  // namespace tagalong::control
