#pragma once
// A velocity command for a differential-drive base.
namespace tagalong::control {

struct Twist {
  double v_mps = 0;     // forward speed
  double w_radps = 0;   // turn rate, counter-clockwise positive
};

}  // namespace tagalong::control
