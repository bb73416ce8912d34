#pragma once
// The SICK LMS200 model: exact ray casting against walls, obstacles taller
// than the beam plane and every leg, then range noise, maximum range and
// optional mixed pixels at depth edges.
#include <cstdint>
#include <vector>

#include "core/laser_scan.hpp"
#include "core/rng.hpp"
#include "experiments/sim/person_motion.hpp"
#include "experiments/sim/ray_caster.hpp"
#include "experiments/sim/scenario.hpp"

namespace tagalong::sim {

struct LaserScene {
  const GridRayCaster* grid = nullptr;
  const std::vector<Obstacle>* obstacles = nullptr;
  double leg_radius_m = 0.06;
};

// The geometry the beams see at time t: legs of the people that exist, and
// the obstacles present and tall enough to cross the beam plane.
void scene_shapes(const LaserScene& scene, const std::vector<PersonPose>& people, double sensor_height_m,
                  double t_s, std::vector<Circle>& circles, std::vector<OrientedBox>& boxes);

// One scan from the robot's true pose; `owner` gets the person id per beam
// (-1 for the static world and no return). people[i] has id i.
LaserScan simulate_scan(const LaserScene& scene, const LaserSpec& spec, const Pose2& robot_world,
                        const std::vector<PersonPose>& people, double t_s, Rng& rng,
                        std::vector<std::int16_t>& owner);

}  // namespace tagalong::sim
