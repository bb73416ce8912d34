#pragma once
// Shared by the classifier commands (train, eval, bench-classifier) and the
// demo stage: where the Daimler crops come from, and the HOG / boosting
// options from a config file.
#include <cstdint>
#include <string>

#include "train/jitter.hpp"
#include "train/real_adaboost.hpp"
#include "vision/hog.hpp"

namespace tagalong {

// The Daimler folder to read: `given` if not empty, else <data>/daimler where
// the shared data exists, else the embedded synthetic set, rendered (once)
// into `synthetic_dir`. `synthetic` tells which was chosen.
std::string resolve_daimler_dir(const std::string& given, const std::string& synthetic_dir, std::uint64_t seed,
                                bool& synthetic, int per_class_per_set = 400);

struct ClassifierConfig {
  HogParams hog;
  BoostOptions boost;
  JitterOptions jitter;
};
// Sections `hog`, `boost` and `jitter` of `file` (defaults when file is "").
ClassifierConfig load_classifier_config(const std::string& file);

}  // namespace tagalong
