#include "experiments/mapping/mapping_config.hpp"

#include <filesystem>

#include "core/config.hpp"

namespace tagalong {

mapping::MappingOptions load_mapping_options(const std::string& config_path) {
  std::string path = config_path;
#ifdef TAGALONG_SOURCE_DIR_FOR_DATA
  if (path.empty()) {
    const std::string p = std::string(TAGALONG_SOURCE_DIR_FOR_DATA) + "/configs/paper.yaml";
    if (std::filesystem::exists(p)) path = p;
  }
#endif
  if (path.empty()) return mapping::MappingOptions{};
  return mapping::MappingOptions::from_yaml(ConfigReader::load(path).child("mapping"));
}

}  // namespace tagalong
