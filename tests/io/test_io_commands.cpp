// End-to-end: `tagalong convert`, `tagalong info` on made files.
#include <fstream>
#include <sstream>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "io/log_hdf5.hpp"
#include "io/map_io.hpp"
#include "test_support.hpp"

using namespace tagalong;

using test::read_text;

TEST_CASE("convert a CARMEN log to HDF5, then info on both agrees") {
  test::TempDir tmp("cmd");
  {
    std::ofstream out(tmp.file("a.log"));
    for (int k = 0; k < 12; ++k) {
      out << "FLASER 4 1 2 " << (k == 3 ? "nan" : "3") << " 4 " << k * 0.1 << " 0 0 " << k * 0.1 << " 0 0 "
          << (k == 7 ? 0.05 : 1.0 + k) << " h 0\n";
      out << "ODOM " << k * 0.1 << " 0 0 0 0 0 " << 1.0 + k << " h 0\n";
    }
  }
  REQUIRE(test::run_tagalong("convert " + tmp.file("a.log") + " " + tmp.file("a.h5")) == 0);
  const Log h = io::read_log_hdf5(tmp.file("a.h5"));
  CHECK(h.scans.size() == 12);
  CHECK(h.info.name == "a");
  CHECK(h.info.format == "carmen");

  for (const std::string f : {"a.log", "a.h5"}) {
    CAPTURE(f);
    REQUIRE(test::run_tagalong("info --json " + tmp.file(f), tmp.file("info.json")) == 0);
    const auto j = nlohmann::json::parse(read_text(tmp.file("info.json")));
    CHECK(j["format"] == (f == "a.log" ? "carmen" : "hdf5"));
    CHECK(j["scans"] == 12);
    CHECK(j["beams"] == 4);
    CHECK(j["odometry"] == 12);
    CHECK(j["images"] == 0);
    CHECK(j["invalid_beams"] == 1);
    CHECK(j["non_monotonic_stamps"] == 1);  // scan 7 is stamped 0.05
    CHECK(j["stamps"]["min_s"] == 0.05);
    CHECK(j["stamps"]["max_s"] == 12.0);
  }
  REQUIRE(test::run_tagalong("info " + tmp.file("a.h5"), tmp.file("info.txt")) == 0);
  CHECK(read_text(tmp.file("info.txt")).find("non-monotonic stamps: 1") != std::string::npos);
}

TEST_CASE("info on a map prints size, resolution and cell counts") {
  test::TempDir tmp("cmdmap");
  std::ofstream(tmp.file("m.map")) << "type octile\nheight 2\nwidth 3\nmap\n.@.\n@@.\n";
  REQUIRE(test::run_tagalong("info --json " + tmp.file("m.map"), tmp.file("o.json")) == 0);
  const auto j = nlohmann::json::parse(read_text(tmp.file("o.json")));
  CHECK(j["format"] == "movingai");
  CHECK(j["width"] == 3);
  CHECK(j["height"] == 2);
  CHECK(j["free"] == 3);
  CHECK(j["occupied"] == 3);
  CHECK(j["unknown"] == 0);
}

TEST_CASE("convert and info exit 2 naming the file on bad input") {
  test::TempDir tmp("cmdbad");
  std::ofstream(tmp.file("bad.log")) << "FLASER 9 1 2\n";
  std::ofstream(tmp.file("bad.map")) << "type octile\nheight 1\nwidth 2\nmap\n.?\n";
  CHECK(test::run_tagalong("convert " + tmp.file("bad.log") + " " + tmp.file("o.h5"), "", tmp.file("e1")) == 2);
  CHECK(read_text(tmp.file("e1")).find("bad.log") != std::string::npos);
  CHECK(read_text(tmp.file("e1")).find("line 1 (FLASER)") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(tmp.file("o.h5")));
  CHECK(test::run_tagalong("info " + tmp.file("bad.map"), "", tmp.file("e2")) == 2);
  CHECK(read_text(tmp.file("e2")).find("unknown map cell '?'") != std::string::npos);
  CHECK(test::run_tagalong("info " + tmp.file("missing.h5")) == 2);
}
