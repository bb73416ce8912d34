#pragma once
// How each simulated person looks in the camera: procedural clothes, a real
// person cut out of an INRIA crop, or the target's own look (a look-alike).
// A target cut from a crop sets the target's colours: obstacles and
// procedural people dressed in the scenario's target colours take the crop's
// measured colours, so "in the target's colours" stays true.
#include <cstdint>
#include <string>
#include <vector>

#include "experiments/sim/camera_render.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sim/world.hpp"

namespace tagalong::sim {

struct Appearance {
  std::vector<FigureStyle> styles;  // per person
  std::vector<std::string> labels;  // per person: "procedural", "inria:crop001001a.png", "like_target"
  bool inria_missing = false;       // a person asked for inria and the crops are absent
};

// The target's colours on a thing that is not shaped like a person: the
// cut-out's fully opaque `cell_px` x `cell_px` cells (no background, no mask
// edge), each used equally often in a seeded random order, tiled into a
// `width_px` x `height_px` BGR picture. Its H-S histogram is that of the
// person's opaque cells, while no person outline survives the shuffle. Empty
// when the cut-out has no such cell.
cv::Mat cutout_patchwork(const Cutout& cut, int width_px, int height_px, int cell_px, std::uint64_t seed);

// `pos_dir` = the INRIA pos folder ("" or absent: procedural figures and one
// message on stderr per process). Crops are drawn from `seed`, distinct per
// person, skipping failed cut-outs. Recolours `obstacles` as said above, and
// gives those marked target_texture the target's patchwork (when the target
// is a cut-out; otherwise they keep their plain colour).
Appearance choose_appearance(const Scenario& s, const std::string& pos_dir, std::uint64_t seed,
                             std::vector<Obstacle>& obstacles);

}  // namespace tagalong::sim
