#pragma once
// Helpers shared by the test suites: temporary folders, the shared data
// folder (tests that use it say so and skip visibly where it is absent), and
// running the tagalong executable for end-to-end tests.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <random>
#include <string>

#include <doctest/doctest.h>

namespace tagalong::test {

namespace fs = std::filesystem;

// A fresh folder under the build tree, removed when the object dies.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag = "t") {
    std::random_device rd;
    path = fs::path(TAGALONG_BINARY_DIR) / "test-tmp" / (tag + "-" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

// Whole text file ("" if unreadable).
inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ../shared/data beside the source tree (or $TAGALONG_DATA), or "" if absent.
inline std::string shared_data(const std::string& sub = "") {
  fs::path base;
  if (const char* env = std::getenv("TAGALONG_DATA")) base = env;
  else base = fs::path(TAGALONG_SOURCE_DIR) / ".." / "shared" / "data";
  const fs::path p = sub.empty() ? base : base / sub;
  return fs::exists(p) ? p.lexically_normal().string() : std::string();
}

// Use at the top of a test that needs real data:
//   auto dir = REQUIRE_SHARED_DATA("carmen");
#define REQUIRE_SHARED_DATA(sub)                                                               \
  ::tagalong::test::shared_data(sub);                                                          \
  if (::tagalong::test::shared_data(sub).empty()) {                                            \
    MESSAGE("SKIPPED: needs ../shared/data/" sub " (absent here)");                            \
    return;                                                                                    \
  }

// Path of the built tagalong executable.
inline std::string tagalong_bin() {
  if (const char* env = std::getenv("TAGALONG_BIN")) return env;
  return (fs::path(TAGALONG_BINARY_DIR) / "tagalong").string();
}

// Runs `tagalong ARGS`, stdout to `out_file` (if given); returns the exit code.
inline int run_tagalong(const std::string& args, const std::string& out_file = "",
                        const std::string& err_file = "") {
  std::string cmd = tagalong_bin() + " " + args;
  cmd += out_file.empty() ? " >/dev/null" : " >" + out_file;
  cmd += err_file.empty() ? " 2>/dev/null" : " 2>" + err_file;
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace tagalong::test
