#pragma once
// The mapping options of a run: configs/paper.yaml's `mapping` section, or a
// user's config, or the built-in defaults when neither is found.
#include <string>

#include "mapping/mapping_options.hpp"

namespace tagalong {

// `config_path` empty: the source tree's configs/paper.yaml if present.
mapping::MappingOptions load_mapping_options(const std::string& config_path);

}  // namespace tagalong
