#include "experiments/sim/scenario_paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace tagalong::sim {
namespace fs = std::filesystem;

std::string default_scenarios_dir() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("TAGALONG_SCENARIOS")) candidates.emplace_back(env);
#ifdef TAGALONG_SOURCE_DIR_FOR_DATA
  candidates.push_back(fs::path(TAGALONG_SOURCE_DIR_FOR_DATA) / "configs" / "scenarios");
#endif
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "tagalong" / "configs" / "scenarios");
  for (const auto& c : candidates)
    if (fs::is_regular_file(c / "suite.yaml")) return c.string();
  return "";
}

}  // namespace tagalong::sim
