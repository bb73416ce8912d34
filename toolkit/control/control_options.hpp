#pragma once
// Parameters of the follow and return controllers of a differential-drive
// base. The paper gives only the Pioneer 3's top speed (400 mm/s, section 6);
// every other number is our choice and configs/paper.yaml (section `control`)
// says why.
#include "core/config.hpp"

namespace tagalong::control {

struct ControlOptions {
  double max_speed_mps = 0.4;       // the paper's Pioneer 3
  double max_turn_radps = 1.0;
  double max_accel_mps2 = 0.5;      // forward speed changes at most this fast
  double follow_distance_m = 1.5;   // the paper follows "at a distance"
  double speed_gain = 0.8;          // v = k (d - follow_distance), 1/s
  double turn_gain = 1.5;           // w = k * bearing, 1/s
  double return_lookahead_m = 0.5;  // pure pursuit on the way back
  double goal_tolerance_m = 0.1;    // home when this close to the path's end

  static ControlOptions from_yaml(const ConfigReader& cfg);
};

}  // namespace tagalong::control
