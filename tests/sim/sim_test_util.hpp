#pragma once
// Small scenario files written by the sim tests.
#include <fstream>
#include <string>

#include "test_support.hpp"

namespace tagalong::test {

// A 20 m corridor: the target walks 4 m at 0.35 m/s ahead of the robot, one pedestrian
// comes the other way. `extra` is appended at the top level (YAML).
inline std::string small_scenario(const TempDir& dir, const std::string& name, const std::string& extra = "",
                                  const std::string& people = "") {
  const std::string path = dir.file(name);
  std::ofstream f(path);
  f << "name: small\nfamily: test\nduration_s: 20\nrate_hz: 10\n"
       "world:\n  corridor: {length_m: 20, width_m: 2.0}\n"
    << (people.empty() ? "people:\n"
                         "  - role: target\n"
                         "    clothes: {shirt: [200, 30, 30], trousers: [30, 30, 30]}\n"
                         "    path: [{x_m: 2.0, y_m: 0.0}, {x_m: 6.0, y_m: 0.0, speed_mps: 0.35}]\n"
                         "  - role: pedestrian\n"
                         "    path: [{x_m: 18.0, y_m: -0.5}, {x_m: 1.0, y_m: -0.5, speed_mps: 1.2}]\n"
                       : people)
    << "robot: {x_m: 0.5, y_m: 0.0}\n"
    << extra;
  return path;
}

}  // namespace tagalong::test
