#include "experiments/demo_stage.hpp"

namespace tagalong {

std::vector<DemoStage>& demo_stages() {
  static std::vector<DemoStage> stages;
  return stages;
}

}  // namespace tagalong
