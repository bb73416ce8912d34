// libFuzzer target: CARMEN and DP-SLAM text (plain or gzip) through the
// parsers. Any exception other than InputError, any crash or hang is a bug.
#include <cstddef>
#include <cstdint>

#include "core/error.hpp"
#include "io/log_parsers.hpp"
#include "io/text_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tagalong;
  try {
    const io::TextFile t = io::text_from_bytes("fuzz", data, size, std::uint64_t(64) << 20);
    io::LogReadOptions o;
    (void)io::parse_carmen("fuzz", t.text, o);
  } catch (const InputError&) {
  }
  try {
    (void)io::parse_dpslam("fuzz", std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const InputError&) {
  }
  return 0;
}
