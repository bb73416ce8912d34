#include "control/control_options.hpp"

#include <cmath>
#include <utility>

namespace tagalong::control {

ControlOptions ControlOptions::from_yaml(const ConfigReader& cfg) {
  cfg.allow_only({"max_speed_mps", "max_turn_radps", "max_accel_mps2", "follow_distance_m", "speed_gain",
                  "turn_gain", "return_lookahead_m", "goal_tolerance_m"});
  ControlOptions o;
  cfg.get("max_speed_mps", o.max_speed_mps);
  cfg.get("max_turn_radps", o.max_turn_radps);
  cfg.get("max_accel_mps2", o.max_accel_mps2);
  cfg.get("follow_distance_m", o.follow_distance_m);
  cfg.get("speed_gain", o.speed_gain);
  cfg.get("turn_gain", o.turn_gain);
  cfg.get("return_lookahead_m", o.return_lookahead_m);
  cfg.get("goal_tolerance_m", o.goal_tolerance_m);
  for (const auto& [key, v] : {std::pair<const char*, double>{"max_speed_mps", o.max_speed_mps},
                               {"max_turn_radps", o.max_turn_radps},
                               {"max_accel_mps2", o.max_accel_mps2},
                               {"speed_gain", o.speed_gain},
                               {"turn_gain", o.turn_gain},
                               {"return_lookahead_m", o.return_lookahead_m},
                               {"goal_tolerance_m", o.goal_tolerance_m}})
    if (!(v > 0) || !std::isfinite(v)) cfg.fail(key, "must be a positive number");
  if (!(o.follow_distance_m >= 0) || !std::isfinite(o.follow_distance_m))
    cfg.fail("follow_distance_m", "must be >= 0");
  return o;
}

}  // namespace tagalong::control
