#pragma once
// What the base can do: a command clipped to the speed and turn limits, with
// the forward speed changing at most max_accel_mps2 from the current one.
#include "control/control_options.hpp"
#include "control/twist.hpp"

namespace tagalong::control {

Twist limit_twist(const ControlOptions& o, const Twist& cmd, const Twist& current, double dt_s);

}  // namespace tagalong::control
