#include "control/follow_controller.hpp"

#include <algorithm>
#include <cmath>

namespace tagalong::control {

Twist follow_command(const ControlOptions& o, const Eigen::Vector2d& target) {
  if (!target.allFinite()) return {};
  const double d = target.norm(), bearing = std::atan2(target.y(), target.x());
  Twist t;
  t.v_mps = std::max(0.0, o.speed_gain * (d - o.follow_distance_m)) * std::max(0.0, std::cos(bearing));
  t.w_radps = o.turn_gain * bearing;
  return t;
}

}  // namespace tagalong::control
