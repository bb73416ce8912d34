#include "experiments/paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <omp.h>

namespace tagalong {
namespace fs = std::filesystem;

std::string default_data_dir() {
  if (const char* env = std::getenv("TAGALONG_DATA")) return env;
  for (const fs::path p : {fs::path("../shared/data"), fs::path("shared/data")})
    if (fs::is_directory(p)) return fs::absolute(p).lexically_normal().string();
#ifdef TAGALONG_SOURCE_DIR_FOR_DATA
  const fs::path src = fs::path(TAGALONG_SOURCE_DIR_FOR_DATA) / ".." / "shared" / "data";
  if (fs::is_directory(src)) return fs::absolute(src).lexically_normal().string();
#endif
  return "";
}

std::string data_subdir(const std::string& data_dir, const std::string& sub) {
  if (data_dir.empty()) return "";
  const fs::path p = fs::path(data_dir) / sub;
  return fs::exists(p) ? p.string() : "";
}

int default_threads() { return omp_get_max_threads(); }

}  // namespace tagalong
