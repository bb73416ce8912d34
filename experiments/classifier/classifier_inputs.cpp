#include "experiments/classifier/classifier_inputs.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>

#include "experiments/paths.hpp"
#include "train/synthetic_daimler.hpp"

namespace tagalong {
namespace fs = std::filesystem;

std::string resolve_daimler_dir(const std::string& given, const std::string& synthetic_dir, std::uint64_t seed,
                                bool& synthetic, int per_class_per_set) {
  synthetic = false;
  if (!given.empty()) return given;
  const std::string shared = data_subdir(default_data_dir(), "daimler");
  if (!shared.empty()) return shared;
  synthetic = true;
  // A marker file records the parameters, so a folder rendered with other
  // ones is rendered again rather than silently reused.
  const std::string stamp = "seed " + std::to_string(seed) + " per-class " + std::to_string(per_class_per_set);
  const fs::path marker = fs::path(synthetic_dir) / "SYNTHETIC";
  std::string old;
  if (fs::exists(marker)) std::getline(std::ifstream(marker) >> std::ws, old);
  if (old != stamp) {
    std::cerr << "[data] no ../shared/data/daimler: rendering the embedded synthetic set into " << synthetic_dir << "\n";
    fs::remove_all(synthetic_dir);
    SyntheticDaimlerOptions o;
    o.sets = {"1", "2", "3", "T1", "T2"};
    o.positives_per_set = o.negatives_per_set = per_class_per_set;
    o.seed = seed;
    write_synthetic_daimler(synthetic_dir, o);
    std::ofstream(marker) << stamp << "\n";
  }
  return synthetic_dir;
}

ClassifierConfig load_classifier_config(const std::string& file) {
  ClassifierConfig c;
  if (file.empty()) return c;
  const ConfigReader r = ConfigReader::load(file);
  c.hog = HogParams::from_yaml(r.child("hog"));
  c.boost = BoostOptions::from_yaml(r.child("boost"));
  c.jitter = JitterOptions::from_yaml(r.child("jitter"));
  return c;
}

}  // namespace tagalong
