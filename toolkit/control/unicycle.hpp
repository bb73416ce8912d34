#pragma once
// Differential-drive kinematics: a pose advanced along the exact arc that a
// constant (v, w) traces in dt (a straight line when w is ~0).
#include "core/pose2.hpp"

namespace tagalong::control {

Pose2 drive_arc(const Pose2& p, double v_mps, double w_radps, double dt_s);

}  // namespace tagalong::control
