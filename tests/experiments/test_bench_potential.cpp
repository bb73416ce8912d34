// `tagalong bench-potential` on a made map: the solvers it sets side by side
// agree with each other (multigrid, direct, the red-black reference run to
// convergence), the re-solve equals the full solve of the blocked map, the
// phase times fit in the solve's time; bad folders and map names are named.
#include <filesystem>
#include <fstream>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

using namespace tagalong;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// A 48 x 32 MovingAI map: two rooms joined by a 6-cell door in a wall at
// x = 24 (wide enough that the bench's 3x3 block cannot seal it), and a
// scenario whose last (longest) problem crosses the door.
void write_two_rooms(const std::string& dir) {
  fs::create_directories(dir + "/made");
  std::ofstream map(dir + "/made/rooms.map");
  map << "type octile\nheight 32\nwidth 48\nmap\n";
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 48; ++x) map << ((x == 24 && !(y >= 13 && y <= 18)) ? '@' : '.');
    map << "\n";
  }
  std::ofstream(dir + "/made/rooms.map.scen") << "version 1\n"
                                              << "0\trooms.map\t48\t32\t2\t2\t10\t2\t8\n"
                                              << "0\trooms.map\t48\t32\t3\t4\t44\t27\t45\n";
}

}  // namespace

TEST_CASE("bench-potential: multigrid, direct and the converged reference agree; the re-solve equals a full solve") {
  test::TempDir tmp("benchpotential");
  const std::string maps = tmp.file("maps");
  write_two_rooms(maps);
  const int rc = test::run_tagalong("bench-potential --maps " + maps + " --map made/rooms --ref-max-sweeps 200000 --json",
                                    tmp.file("j.txt"), tmp.file("e.txt"));
  CAPTURE(test::read_text(tmp.file("e.txt")));
  REQUIRE(rc == 0);
  const json j = json::parse(test::read_text(tmp.file("j.txt")));
  REQUIRE(j["rows"].size() == 1);
  const json& r = j["rows"][0];
  CHECK(r["map"] == "made/rooms");
  CHECK(r["unknowns"] == 48 * 32 - 26 - 1);  // free cells but the goal
  const double tol = j["tolerance"].get<double>();
  CHECK(r["multigrid_residual"].get<double>() <= tol);
  CHECK(r["reference_converged"] == true);
  CHECK(r["speedup_vs_reference"].get<double>() > 0);
  // Both exact solves of the same equation: they agree far below the tolerance's effect on U.
  CHECK(r["max_rel_diff_multigrid_direct"].get<double>() < 1e-5);
  CHECK(r["cells_reachable_in_one_only_multigrid_direct"] == 0);
  CHECK(r["laplace_reached"] == true);
  // The 3x3 block dropped mid-path: the re-solve reaches the tolerance and the full solve's field and path.
  CHECK(r["resolve_residual"].get<double>() <= tol);
  CHECK(r["resolve_max_rel_diff_to_full"].get<double>() < 1e-5);
  CHECK(r["resolve_cells_reachable_in_one_only"] == 0);
  CHECK(r["resolve_start_cut_off"] == false);
  CHECK(r["resolve_paths_reached"] == true);
  CHECK(r["resolve_path_vs_full_cells"].get<double>() < 0.01);
  // Where the time went: the phases are parts of the whole.
  const json& cold = r["phases"]["cold"];
  const double cold_parts = cold["guess_ms"].get<double>() + cold["setup_ms"].get<double>() +
                            cold["newton_ms"].get<double>() + cold["linear_ms"].get<double>();
  CHECK(cold_parts > 0);
  CHECK(cold_parts <= r["multigrid_ms"].get<double>());
  CHECK(cold["bicgstab_iterations"] == r["multigrid_linear_iterations"]);
  const json& re = r["phases"]["resolve"];
  CHECK(re["guess_ms"].get<double>() == 0);  // a re-solve keeps the guess and the hierarchy
  CHECK(re["setup_ms"].get<double>() == 0);
  CHECK(re["newton_ms"].get<double>() + re["linear_ms"].get<double>() <= r["resolve_ms"].get<double>());
  CHECK(re["near_field_ms"].get<double>() + re["newton_ms"].get<double>() + re["linear_ms"].get<double>() <=
        r["resolve_ms"].get<double>());
  CHECK(cold["near_field_ms"].get<double>() == 0);  // only a re-solve has a near field
}

TEST_CASE("bench-potential: a missing folder or map is named, exit 2") {
  test::TempDir tmp("benchpotential_bad");
  CHECK(test::run_tagalong("bench-potential --maps " + tmp.file("nowhere") + " --json", tmp.file("o.txt"),
                           tmp.file("e.txt")) == 2);
  CHECK(test::read_text(tmp.file("e.txt")).find("--maps") != std::string::npos);
  write_two_rooms(tmp.file("maps"));
  CHECK(test::run_tagalong("bench-potential --maps " + tmp.file("maps") + " --map made/absent --json", tmp.file("o.txt"),
                           tmp.file("e.txt")) == 2);
  CHECK(test::read_text(tmp.file("e.txt")).find("absent.map") != std::string::npos);
  // Values that would make the figures meaningless: a NaN or non-positive tolerance, no threads, no sweeps.
  for (const std::string bad : {"--tol nan", "--tol 0", "--tol 2", "--threads 0", "--ref-max-sweeps 0"}) {
    CAPTURE(bad);
    CHECK(test::run_tagalong("bench-potential --maps " + tmp.file("maps") + " --map made/rooms " + bad, tmp.file("o.txt"),
                             tmp.file("e.txt")) == 2);
    CHECK(test::read_text(tmp.file("e.txt")).find(bad.substr(0, bad.find(' '))) != std::string::npos);
  }
}
