#pragma once
// The follow law: keep the person at follow_distance_m. Forward speed grows
// with the distance beyond it and fades with the bearing (a person beside
// the robot is turned to first); the robot never backs away from a person who
// comes closer, it waits. Turn rate in proportion to the bearing.
#include <Eigen/Core>

#include "control/control_options.hpp"
#include "control/twist.hpp"

namespace tagalong::control {

// `target_base_m`: the person in the robot's base frame (x ahead, y left).
// Unlimited: pass the result through limit_twist.
Twist follow_command(const ControlOptions& o, const Eigen::Vector2d& target_base_m);

}  // namespace tagalong::control
