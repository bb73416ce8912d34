#pragma once
// Real pedestrian trajectories: ETH/UCY obsmat.txt (rows "frame id x z y vx vz
// vy", metres; z unused), mapped into the simulated world.
#include <map>
#include <string>
#include <vector>

#include "experiments/sim/person_motion.hpp"

namespace tagalong::sim {

struct ObsmatTrack {
  std::vector<Key> keys;  // file time (s) and file x, y
};

// Reads every track; time = frame / frames-per-step * step_s, where the frame
// step is the smallest gap between consecutive rows of one id (the files are
// sampled at 2.5 fps, 0.4 s). Throws InputError naming the line on bad rows.
std::map<int, ObsmatTrack> read_obsmat(const std::string& path, double step_s = 0.4);

// Keys of one track in world coordinates: rotate by rotation_rad, offset, keep
// the window [t0, t1] (seconds from the track's first sample) and shift it so
// t0 plays at scenario time start_s.
std::vector<Key> map_track(const ObsmatTrack& track, double offset_x_m, double offset_y_m,
                           double rotation_rad, double t0_s, double t1_s, double start_s);

}  // namespace tagalong::sim
