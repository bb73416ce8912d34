// `tagalong bench-planners` as a batch on made maps: every map of every set,
// a chosen planner subset, a broken map recorded and the others kept, a
// rerun that skips finished maps, and a map redone on its own giving the same
// numbers as in the whole batch (each map has its own OMPL stream).
#include <filesystem>
#include <fstream>
#include <map>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

using namespace tagalong;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// A 24 x 16 MovingAI map with a wall at x = 12 and a gap in rows 3..5, and a
// scenario of two problems across the wall.
void write_wall_map(const std::string& dir, const std::string& name, int gap_row) {
  fs::create_directories(dir);
  std::ofstream map(dir + "/" + name + ".map");
  map << "type octile\nheight 16\nwidth 24\nmap\n";
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 24; ++x) map << ((x == 12 && !(y >= gap_row && y <= gap_row + 2)) ? '@' : '.');
    map << "\n";
  }
  std::ofstream(dir + "/" + name + ".map.scen") << "version 1\n"
                                                << "0\t" << name << ".map\t24\t16\t2\t12\t21\t12\t0\n"
                                                << "0\t" << name << ".map\t24\t16\t3\t2\t20\t14\t0\n";
}

// planner -> per-problem path lengths of one map's result file.
std::map<std::string, std::vector<double>> lengths(const std::string& result_file) {
  const json r = json::parse(test::read_text(result_file));
  std::map<std::string, std::vector<double>> out;
  for (const auto& p : r["problems"])
    for (const auto& run : p["runs"]) out[run["planner"]].push_back(run["length_m"].get<double>());
  return out;
}

}  // namespace

TEST_CASE("bench-planners: every map, a planner subset, a broken map kept out, a rerun that resumes") {
  test::TempDir tmp("benchplanners");
  const std::string maps = tmp.file("maps");
  write_wall_map(maps + "/walls", "a", 3);
  write_wall_map(maps + "/walls", "b", 9);
  write_wall_map(maps + "/other", "c", 6);
  fs::create_directories(maps + "/broken");
  std::ofstream(maps + "/broken/bad.map") << "type octile\nheight 3\nwidth 4\nmap\n....\n..\n";
  std::ofstream(maps + "/broken/bad.map.scen") << "version 1\n0\tbad.map\t4\t3\t0\t0\t3\t0\t3\n";

  const std::string out = tmp.file("out");
  const std::string args = "bench-planners --maps " + maps +
                           " --maps-per-set 0 --per-map 2 --planners laplace,astar,rrtconnect --time-limit 0.5 --out " +
                           out;
  const int rc = test::run_tagalong(args + " --jobs 2 --json", tmp.file("j.txt"), tmp.file("e.txt"));
  CAPTURE(test::read_text(tmp.file("e.txt")));
  REQUIRE(rc == 0);
  const json j = json::parse(test::read_text(tmp.file("j.txt")));
  // Rows only for the planners asked, per set; "walls" holds 2 maps x 2 problems.
  std::map<std::string, json> row;
  for (const auto& r : j["rows"]) row[r["set"].get<std::string>() + "/" + r["planner"].get<std::string>()] = r;
  CHECK(row.size() == 6);
  CHECK(row.count("walls/rrt") == 0);
  CHECK(row["walls/laplace"]["problems"] == 4);
  CHECK(row["other/laplace"]["problems"] == 2);
  CHECK(row["walls/laplace"]["success"] == 1.0);
  CHECK(row["walls/astar"]["length_ratio_mean"].get<double>() == doctest::Approx(1.0));
  CHECK(row["walls/laplace"]["length_ratio_mean"].get<double>() >= 1.0);
  CHECK(row["walls/laplace"]["clearance_min_mean"].get<double>() >= 0.5);
  // The broken map: recorded with the file and the line, the batch went on.
  REQUIRE(j["failed"].size() == 1);
  CHECK(j["failed"][0]["map"] == "broken/bad");
  CHECK(j["failed"][0]["error"].get<std::string>().find("bad.map: line") != std::string::npos);
  CHECK(test::read_text(out + "/summary.md").find("broken/bad") != std::string::npos);
  CHECK(test::read_text(out + "/runs.csv").find("walls,b,1,rrtconnect,") != std::string::npos);

  // A rerun skips the finished maps and retries the failed one; a map whose
  // result is gone is redone, alone and in one process, with the numbers it
  // had in the batch of three at two at once.
  const std::string b_file = out + "/maps/walls__b.json";
  const auto before = lengths(b_file);
  REQUIRE(before.at("rrtconnect").size() == 2);
  fs::remove(b_file);
  REQUIRE(test::run_tagalong(args + " --jobs 1", "", tmp.file("e2.txt")) == 0);
  const std::string e2 = test::read_text(tmp.file("e2.txt"));
  CHECK(e2.find("4 maps: 2 run, 2 already done") != std::string::npos);
  CHECK(lengths(b_file) == before);
  // Other options: every map is redone.
  REQUIRE(test::run_tagalong(args + " --seed 7", "", tmp.file("e3.txt")) == 0);
  CHECK(test::read_text(tmp.file("e3.txt")).find("4 maps: 4 run, 0 already done") != std::string::npos);

  // Bad usage names the option.
  CHECK(test::run_tagalong("bench-planners --maps " + maps + " --planners laplace,foo --out " + out, "",
                           tmp.file("e4.txt")) == 2);
  CHECK(test::read_text(tmp.file("e4.txt")).find("--planners: unknown planner 'foo'") != std::string::npos);
  CHECK(test::run_tagalong("bench-planners --maps " + maps + " --jobs 0 --out " + out) == 2);
}
