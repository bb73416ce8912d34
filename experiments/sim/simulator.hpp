#pragma once
// Scenario in, simulated Log out: laser scans, odometry, camera frames and
// ground truth per scan. Deterministic: the same scenario and seed give the
// same Log, whatever the thread count.
#include <cstdint>
#include <string>
#include <vector>

#include "core/log.hpp"
#include "experiments/sim/person_motion.hpp"
#include "experiments/sim/ray_caster.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sim/world.hpp"

namespace tagalong::sim {

struct SimOptions {
  std::string data_dir;      // ../shared/data (trajectories, INRIA crops); may be ""
  bool camera = true;        // false: skip image rendering (truth boxes are still computed)
};

// Everything that does not change during a run, checked against the scenario:
// people inside walls, paths through obstacles, trajectories that do not parse
// are InputErrors naming the field.
struct SimWorld {
  World world;
  std::vector<PersonMotion> people;  // index = person id; 0 = the target
  std::vector<PersonSpec> specs;
};
SimWorld build_sim_world(const Scenario& s, const SimOptions& opt);

Log simulate(const Scenario& s, std::uint64_t seed, const SimOptions& opt = {});

}  // namespace tagalong::sim
