#pragma once
// Where the scenario families are at run time.
#include <string>

namespace tagalong::sim {

// $TAGALONG_SCENARIOS, else the source tree's configs/scenarios, else the
// installed share/tagalong/configs/scenarios; "" when none has suite.yaml.
std::string default_scenarios_dir();

}  // namespace tagalong::sim
