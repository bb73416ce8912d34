#pragma once
// Walkers that do not walk through each other, the robot, walls or
// obstacles. Each person keeps its scripted (or replayed) path as the place
// it wants to be; an avoidance offset is added to it, driven by a social
// force (Helbing & Molnar 1995: exponential repulsion from other people and
// the robot, stronger for what is ahead, evaluated both now and at the
// predicted closest approach within a horizon, a velocity-obstacle flavour
// that makes walkers dodge before contact; repulsion from walls via a distance
// transform of the map and from obstacles), a spring back onto the path and
// damping. Head-on meetings are broken by passing on the right. Integrated
// with the simulator's fixed substeps in a fixed order: deterministic.
#include <vector>
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "experiments/sim/person_motion.hpp"
#include "experiments/sim/world.hpp"

namespace tagalong::sim {

struct AvoidanceOptions {
  bool enabled = true;
  double person_radius_m = 0.25;  // body, for contact distances (our choice)
  double robot_radius_m = 0.3;    // Pioneer 3 footprint
  double strength_mps2 = 2.0;     // A: repulsion at contact
  double range_m = 0.3;           // B: repulsion falls by e over this distance
  double wall_strength_mps2 = 4.0, wall_range_m = 0.1;
  double spring_per_s2 = 1.0, damping_per_s = 2.0;  // back onto the scripted path
  double max_speed_mps = 0.8, max_offset_m = 1.2;
  double rear_weight = 0.3;       // lambda: how much what is behind matters
  double horizon_s = 2.0;         // anticipation: repel from the closest approach within this time
};

class Crowd {
 public:
  Crowd(const std::vector<PersonMotion>& people, const World& world, AvoidanceOptions o = {});
  // Advances every offset by dt at time t (the robot at robot_xy).
  void step(double t_s, double dt_s, const Eigen::Vector2d& robot_xy);
  // Person i at t: its scripted pose moved by its offset (legs with it), the
  // offset's velocity added. t must be the time of the last step.
  PersonPose pose(std::size_t i, double t_s) const;
  std::size_t size() const { return people_.size(); }
  const Eigen::Vector2d& offset(std::size_t i) const { return offset_[i]; }

 private:
  double wall_distance(const Eigen::Vector2d& p, Eigen::Vector2d& away) const;
  const std::vector<PersonMotion>& people_;
  const World& world_;
  AvoidanceOptions o_;
  cv::Mat dist_m_;  // distance to the nearest wall cell, per cell (CV_32F)
  std::vector<Eigen::Vector2d> offset_, vel_;
};

}  // namespace tagalong::sim
