// The README's main job, end to end: `tagalong demo --quick` without the
// shared data runs every stage on the embedded defaults and writes a report
// with each stage's section.
#include <fstream>
#include <sstream>

#include <doctest/doctest.h>

#include "test_support.hpp"

using namespace tagalong;

TEST_CASE("demo --quick runs the whole pipeline without ../shared/data") {
  test::TempDir tmp("demo");
  const std::string out = tmp.file("out");
  const int rc = test::run_tagalong("demo --quick --threads 2 --data " + tmp.file("no-data") + " --out " + out,
                                    tmp.file("stdout.txt"), tmp.file("stderr.txt"));
  std::ifstream err(tmp.file("stderr.txt"));
  std::stringstream es;
  es << err.rdbuf();
  CAPTURE(es.str());
  REQUIRE(rc == 0);
  std::ifstream rep(out + "/report.md");
  REQUIRE(rep.good());
  std::stringstream ss;
  ss << rep.rdbuf();
  const std::string report = ss.str();
  for (const char* stage : {"| classifier |", "| simulate |", "| track |", "| map |", "| plan |"}) {
    CAPTURE(stage);
    CHECK(report.find(stage) != std::string::npos);
  }
  CHECK(report.find("embedded defaults") != std::string::npos);
  CHECK(report.find("Return planning") != std::string::npos);
}
