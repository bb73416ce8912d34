// libFuzzer target: ROS1 bags through read_rosbag (rosbag_storage needs a
// file, so each input is written to one first).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/log_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tagalong;
  static const std::string path = "/tmp/tagalong-fuzz-" + std::to_string(::getpid()) + ".bag";
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  try {
    (void)io::read_rosbag(path);
  } catch (const InputError&) {
  }
  return 0;
}
