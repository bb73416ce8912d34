// libFuzzer target: MovingAI .map and .map.scen, map_server .yaml + .pgm.
// The first byte picks the parser; for map_server the rest is split at the
// first "\n---\n" into the YAML and the picture it may name (m.pgm).
#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/map_io.hpp"

namespace {
const std::string& dir() {
  static const std::string d = [] {
    std::string p = "/tmp/tagalong-fuzz-map-" + std::to_string(::getpid());
    ::mkdir(p.c_str(), 0700);
    return p;
  }();
  return d;
}
void put(const std::string& path, const std::string& s) { std::ofstream(path, std::ios::binary) << s; }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tagalong;
  if (size < 1) return 0;
  const std::string body(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    switch (data[0] % 3) {
      case 0:
        put(dir() + "/m.map", body);
        (void)io::read_movingai_map(dir() + "/m.map");
        break;
      case 1:
        put(dir() + "/m.map.scen", body);
        (void)io::read_movingai_scen(dir() + "/m.map.scen");
        break;
      default: {
        const std::size_t cut = body.find("\n---\n");
        put(dir() + "/m.yaml", body.substr(0, cut));
        put(dir() + "/m.pgm", cut == std::string::npos ? std::string() : body.substr(cut + 5));
        (void)io::read_map_server(dir() + "/m.yaml");
      }
    }
  } catch (const InputError&) {
  }
  return 0;
}
