#pragma once
// Real pedestrian appearance for the simulated camera: people cut out of the
// INRIA person crops (96x160 PNG, the 64x128 person window at offset (16,16))
// with cv::grabCut, kept as BGRA pictures tight around the person with a soft
// alpha edge. Each crop is cut once per process (a thread-safe cache keyed by
// the crop's path), so a suite never repeats grabCut per frame or per log, and
// the cut-out is kept as a PNG in $TAGALONG_CACHE (default ~/.cache/tagalong)
// keyed by the crop's name and size, so later runs skip grabCut altogether.
#include <memory>
#include <string>
#include <vector>
#include <opencv2/core.hpp>

#include "experiments/sim/world.hpp"

namespace tagalong::sim {

struct Cutout {
  cv::Mat bgra;         // tight around the person: top row = top of the head, bottom row = feet
  Rgb shirt, trousers;  // median colours of the upper body and the legs (for truth and look-alikes)
  std::string source;   // crop file name
  double coverage = 0;  // share of the person window the mask covers
};

// The crops of an INRIA `pos` folder, sorted by name; empty when it is absent.
std::vector<std::string> inria_crops(const std::string& pos_dir);

// Cuts the person out of one crop (BGR, 96x160, window at (16,16)):
// grabCut initialised with the known window (outside = background, a
// body-shaped core = probable person), largest component kept, alpha
// feathered over ~1.5 px. Deterministic (OpenCV's RNG is reseeded).
Cutout cut_out_person(const cv::Mat& crop_bgr, const std::string& source = "");

// The cut-out of a crop file, computed once per process (or read from the
// cache file). Throws
// RuntimeError when the file cannot be read.
std::shared_ptr<const Cutout> inria_cutout(const std::string& crop_path);

// How evenly the mask's body lies about the spine: the spine is the median
// column centre of the mask over its top 15 % of rows (the head), and the
// result is min/max of the mask's pixel counts left and right of it over the
// rows 15-60 % (shoulders to hips). A person seen from any side is about
// even (median over the INRIA cut-outs 0.68); grabCut results that kept a
// piece of background beside the person (a wall, a sign, a pole, a second
// person) are lopsided. 0 for an empty mask.
double mask_symmetry(const cv::Mat& bgra);

// INRIA's cyclist crops (person_and_bike_*), by file name.
bool is_cyclist_crop(const std::string& name);

// Whether a cut-out is good enough to show: not a failed cut (tiny or flat),
// not a cyclist (INRIA's person_and_bike_* crops: the bike is in the mask, and
// a bike is not what the robot follows) and not lopsided (mask_symmetry <
// 0.2: background kept beside the person; 0.2 rejects 12 of the 261
// otherwise usable cut-outs, of which we judged 11 bad by eye).
bool usable(const Cutout& c);

}  // namespace tagalong::sim
