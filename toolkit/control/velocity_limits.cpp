#include "control/velocity_limits.hpp"

#include <algorithm>
#include <cmath>

namespace tagalong::control {

Twist limit_twist(const ControlOptions& o, const Twist& cmd, const Twist& current, double dt_s) {
  // A NaN command (a broken estimate upstream) stops the base instead of
  // passing through the clamps unchanged.
  const double v_cmd = std::isfinite(cmd.v_mps) ? cmd.v_mps : 0.0;
  const double w_cmd = std::isfinite(cmd.w_radps) ? cmd.w_radps : 0.0;
  const double dv = o.max_accel_mps2 * std::max(0.0, dt_s);
  Twist out;
  out.v_mps = std::clamp(std::clamp(v_cmd, -o.max_speed_mps, o.max_speed_mps), current.v_mps - dv, current.v_mps + dv);
  out.v_mps = std::clamp(out.v_mps, -o.max_speed_mps, o.max_speed_mps);
  out.w_radps = std::clamp(w_cmd, -o.max_turn_radps, o.max_turn_radps);
  return out;
}

}  // namespace tagalong::control
