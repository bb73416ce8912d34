#include "core/atomic_file.hpp"

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "core/error.hpp"

namespace tagalong {

void write_file_atomically(const std::string& path, const std::string& text) {
  // The process id in the temporary name: concurrent writers of one result
  // (two batches on one folder) do not write into each other's file.
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::trunc | std::ios::binary);
    f << text;
    f.flush();
    if (!f) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw RuntimeError("cannot write " + tmp);
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw RuntimeError("cannot rename " + tmp + " to " + path + ": " + ec.message());
  }
}

}  // namespace tagalong
