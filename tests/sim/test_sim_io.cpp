#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>
#include <chrono>

#include <doctest/doctest.h>

#include "experiments/sim/scenario.hpp"
#include "experiments/sim/simulator.hpp"
#include "experiments/sim/suite.hpp"
#include "io/log_hdf5.hpp"
#include "sim_test_util.hpp"

using namespace tagalong;
using namespace tagalong::sim;

namespace {
std::string bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
}  // namespace

TEST_CASE("a simulated log survives the HDF5 round trip with its truth") {
  test::TempDir tmp("simio");
  const Scenario s = load_scenario(test::small_scenario(tmp, "s.yaml", "camera: {enabled: false}\n"));
  const Log log = simulate(s, 3);
  io::write_log_hdf5(log, tmp.file("a.h5"));
  const Log back = io::read_log_hdf5(tmp.file("a.h5"));
  REQUIRE(back.scans.size() == log.scans.size());
  REQUIRE(back.truth.size() == log.truth.size());
  CHECK(back.info.attributes.at("family") == "test");
  CHECK(back.info.format == "sim");
  for (std::size_t k = 0; k < log.truth.size(); k += 17) {
    CHECK(back.scans[k].ranges_m == log.scans[k].ranges_m);
    CHECK(back.truth[k].beam_owner == log.truth[k].beam_owner);
    CHECK(back.truth[k].other_in_view == log.truth[k].other_in_view);
    REQUIRE(back.truth[k].target);
    CHECK(back.truth[k].target->x_m == log.truth[k].target->x_m);
    CHECK(back.truth[k].others.size() == log.truth[k].others.size());
    CHECK(back.truth[k].robot_world.x_m == log.truth[k].robot_world.x_m);
  }
}

TEST_CASE("a suite writes the same files for the same seed whatever the thread count") {
  test::TempDir tmp("simsuite");
  test::small_scenario(tmp, "s.yaml", "camera: {enabled: false}\n");
  std::ofstream(tmp.file("suite.yaml")) << "seed: 5\nfamilies: [{scenario: s.yaml}]\n"
                                           "vary: {extra_pedestrians_max: 2, duration_scale: 0.4}\n";
  const SuiteSpec suite = load_suite(tmp.file("suite.yaml"));
  const auto a = simulate_suite(suite, 3, tmp.file("one"), 1, "", false);
  // A second later: nothing in the files may depend on the wall clock.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  const auto b = simulate_suite(suite, 3, tmp.file("two"), 2, "", false);
  REQUIRE(a.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(std::filesystem::path(a[i]).filename() == std::filesystem::path(b[i]).filename());
    CHECK(bytes(a[i]) == bytes(b[i]));
  }
  // Different logs of one suite differ.
  CHECK(bytes(a[0]) != bytes(a[1]));
  const Log l = io::read_log_hdf5(a[1]);
  CHECK(l.info.attributes.at("family") == "test");
  CHECK(l.info.attributes.at("suite_index") == "1");
}
