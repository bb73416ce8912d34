// `tagalong plan` end to end on made maps: a MovingAI .map with a scenario
// file and a map_server .yaml, with a new obstacle and the re-solve.
#include <cmath>
#include <fstream>
#include <sstream>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "io/map_io.hpp"
#include "test_support.hpp"

using namespace tagalong;

namespace {
std::string slurp(const std::string& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
int csv_rows(const std::string& f) {
  std::ifstream in(f);
  std::string line;
  int n = -1;  // header
  while (std::getline(in, line)) ++n;
  return n;
}
}  // namespace

TEST_CASE("plan: a MovingAI map with a wall and a gap, from a scenario line, then a new obstacle in the gap") {
  test::TempDir tmp("plancmd");
  // 30 x 20, a wall at x = 15 with a 4-cell gap at the top rows 2..5.
  std::ofstream map(tmp.file("wall.map"));
  map << "type octile\nheight 20\nwidth 30\nmap\n";
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 30; ++x) map << ((x == 15 && !(y >= 2 && y <= 5) && y != 16) ? '@' : '.');
    map << "\n";
  }
  map.close();
  std::ofstream(tmp.file("wall.map.scen")) << "version 1\n0\twall.map\t30\t20\t3\t10\t27\t10\t26.0\n";
  const std::string out = tmp.file("out");
  const int rc = test::run_tagalong("plan " + tmp.file("wall.map") + " --index 0 --obstacle 15 4 2.5 --json --out " + out,
                                    tmp.file("stdout.txt"), tmp.file("stderr.txt"));
  CAPTURE(slurp(tmp.file("stderr.txt")));
  REQUIRE(rc == 0);
  const auto j = nlohmann::json::parse(slurp(tmp.file("stdout.txt")));
  CHECK(j["plan"]["status"] == "ok");
  CHECK(j["plan"]["solver"] == "multigrid");
  CHECK(j["plan"]["residual"].get<double>() <= 1e-6);
  // Through the top gap (rows 2..5) or the one-cell hole at row 16: either way
  // longer than the straight 24 cells.
  const double len1 = j["plan"]["length_m"];
  CHECK(len1 > 24.0);
  CHECK(j["plan"]["clearance_min_m"].get<double>() >= 0.5);
  // The obstacle closes the top gap; only the one-cell hole at row 16 is left.
  CHECK(j["replan"]["status"] == "ok");
  CHECK(j["replan"]["solver"] == "multigrid_warm");
  CHECK(j["replan"]["length_m"].get<double>() >= len1 - 1e-9);
  CHECK(j["scenario_optimal_length"].get<double>() == doctest::Approx(26.0));
  CHECK(csv_rows(out + "/path.csv") > 20);
  CHECK(csv_rows(out + "/replan_path.csv") > 20);
  CHECK(std::ifstream(out + "/plan.png").good());
  // The re-planned path passes the hole: some point within a cell of (15.5, 20 - 1 - 16 + 0.5).
  std::ifstream csv(out + "/replan_path.csv");
  std::string line;
  std::getline(csv, line);
  double best = 1e9;
  while (std::getline(csv, line)) {
    double x = 0, y = 0;
    char comma = 0;
    std::istringstream(line) >> x >> comma >> y;
    best = std::min(best, std::hypot(x - 15.5, y - 3.5));
  }
  CHECK(best < 1.0);
  // Bad input: a start inside the wall is a clean failure (exit 1, status named).
  CHECK(test::run_tagalong("plan " + tmp.file("wall.map") + " --start 15 10 --goal 27 10 --json --out " + out,
                           tmp.file("bad.txt")) == 1);
  CHECK(nlohmann::json::parse(slurp(tmp.file("bad.txt")))["plan"]["status"] == "start_invalid");
  CHECK(test::run_tagalong("plan " + tmp.file("wall.map") + " --index 5 --out " + out) == 2);
  // A goal far beyond int's range is off the map (it overflowed an int cast
  // before, the JSON said -2147483647.5), and its coordinates are the user's.
  CHECK(test::run_tagalong("plan " + tmp.file("wall.map") + " --start 3 10 --goal 1e300 10 --json --out " + out,
                           tmp.file("far.txt")) == 1);
  const auto far = nlohmann::json::parse(slurp(tmp.file("far.txt")));
  CHECK(far["plan"]["status"] == "goal_invalid");
  CHECK(far["goal_m"][0].get<double>() > 1e299);
  // A new obstacle whose radius covers the map: the re-plan ends at once
  // (it looped over (2e9)^2 cells before) with the goal (checked first) and
  // the start blocked, and every map cell is in the obstacle.
  CHECK(test::run_tagalong("plan " + tmp.file("wall.map") + " --index 0 --obstacle 15 4 1e9 --json --out " + out,
                           tmp.file("huge.txt")) == 1);
  const auto huge = nlohmann::json::parse(slurp(tmp.file("huge.txt")));
  CHECK(huge["plan"]["status"] == "ok");
  CHECK(huge["replan"]["status"] == "goal_invalid");
  CHECK(huge["obstacle"]["cells"] == 30 * 20);
}

TEST_CASE("plan: a map_server map in metres with the robot radius") {
  test::TempDir tmp("plancmd2");
  OccupancyGrid g(80, 40, 0.05, Cell::Free);  // 4 m x 2 m
  for (int x = 0; x < 80; ++x) g.at(x, 0) = g.at(x, 39) = Cell::Occupied;
  for (int y = 0; y < 40; ++y) g.at(0, y) = g.at(79, y) = Cell::Occupied;
  io::write_map_server(g, tmp.file("room.yaml"));
  const std::string out = tmp.file("out");
  const int rc = test::run_tagalong("plan " + tmp.file("room.yaml") +
                                        " --start 0.5 1.0 --goal 3.5 1.0 --robot-radius 0.2 --json --out " + out,
                                    tmp.file("stdout.txt"));
  REQUIRE(rc == 0);
  const auto j = nlohmann::json::parse(slurp(tmp.file("stdout.txt")));
  CHECK(j["plan"]["status"] == "ok");
  CHECK(j["plan"]["length_m"].get<double>() == doctest::Approx(3.0).epsilon(0.05));
  CHECK(j["plan"]["clearance_min_m"].get<double>() >= 0.2);
  CHECK(j["robot_radius_m"].get<double>() == doctest::Approx(0.2));
}
