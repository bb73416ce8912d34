#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <doctest/doctest.h>

#include "experiments/mapping/made_scene.hpp"
#include "experiments/mapping/map_eval.hpp"
#include "experiments/mapping/removal_check.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sim/simulator.hpp"
#include "mapping/trajectory_builder.hpp"
#include "io/log_hdf5.hpp"
#include "io/map_io.hpp"
#include "test_support.hpp"

using namespace tagalong;

TEST_CASE("Made outward way: the followed person and the passer-by leave no occupied cell") {
  const Log log = scene::made_outward_log(40, 1);
  const auto rc = eval::check_moving_object_removal(log, mapping::OccupancyOptions{});
  REQUIRE(rc.available);
  CHECK(rc.person_cells > 100);
  CHECK(rc.person_occupied == 0);
  CHECK(rc.wall_near_fraction() >= 0.98);
}

TEST_CASE("tagalong map and map-eval on a made HDF5 log") {
  test::TempDir dir("map");
  Log log = scene::made_outward_log(25, 2);
  const std::string h5 = dir.file("made.h5");
  io::write_log_hdf5(log, h5);
  REQUIRE(test::run_tagalong("map " + h5 + " --out " + dir.file("out")) == 0);
  for (const char* f : {"static_map.png", "map.yaml", "map.pgm", "trajectory.csv", "map_trajectory.png"})
    CHECK(std::filesystem::exists(dir.file(std::string("out/") + f)));
  const OccupancyGrid g = io::read_map(dir.file("out/map.yaml"));
  CHECK(g.count(Cell::Occupied) > 100);
  CHECK(g.resolution_m == doctest::Approx(0.05));

  REQUIRE(test::run_tagalong("map-eval --json " + h5 + " " + dir.file("missing.log"), dir.file("eval.json")) == 1);
  std::ifstream in(dir.file("eval.json"));
  const auto j = nlohmann::json::parse(in);
  REQUIRE(j["logs"].size() == 1);  // the missing log is reported and skipped
  REQUIRE(j["failed"].size() == 1);  // ...with its cause
  CHECK(j["failed"][0]["log"] == dir.file("missing.log"));
  CHECK(j["failed"][0]["error"].get<std::string>().find("missing.log") != std::string::npos);
  const auto& l = j["logs"][0];
  CHECK(l["scans"] == 25);
  REQUIRE(l["methods"].size() >= 2);
  CHECK(l["methods"][0]["name"] == "odometry");
  CHECK(l["methods"][1]["name"] == "icp");
  for (const char* k : {"rpe1_trans_m", "rpe1_rot_deg", "rpe10_trans_m", "rpe10_rot_deg", "ate_m", "gross_fraction",
                        "ms_per_pair"})
    CHECK(l["methods"][1].contains(k));
  CHECK(l["methods"][1]["rpe1_rot_deg"].get<double>() < l["methods"][0]["rpe1_rot_deg"].get<double>());
  // A log without reference poses cannot be evaluated: reported, exit 2.
  log.reference_poses.clear();
  log.truth.clear();
  io::write_log_hdf5(log, dir.file("noref.h5"));
  CHECK(test::run_tagalong("map-eval " + dir.file("noref.h5")) == 2);
}

TEST_CASE("Simulated paper corridor: no person cell in the static map, wall cells present") {
  sim::SimOptions so;
  so.camera = false;
  const Log log = sim::simulate(
      sim::load_scenario((std::filesystem::path(TAGALONG_SOURCE_DIR) / "configs/scenarios/paper_corridor.yaml").string()),
      1, so);
  REQUIRE(!log.truth.empty());
  mapping::OccupancyOptions opt;
  const auto rc = eval::check_moving_object_removal(log, opt);
  REQUIRE(rc.available);
  CHECK(rc.person_cells > 500);
  CHECK(rc.person_occupied == 0);
  CHECK(rc.wall_near_fraction() >= 0.98);
  // The target stands still at the end and is never seen through: without
  // its tracked position it would stay as a wall (the check can fail).
  opt.followed_person_radius_m = 0;
  const auto bare = eval::check_moving_object_removal(log, opt);
  CHECK(bare.target_occupied > 0);
  // Our ICP's map, with the followed person left out of the match: no
  // person cell either.
  const auto t = mapping::build_trajectory(log, mapping::Matcher::PlIcp, {},
                                           [&log](std::size_t k) { return eval::tracked_people_at(log, k); });
  const auto on_icp = eval::check_moving_object_removal(log, mapping::OccupancyOptions{}, &t.poses);
  CHECK(on_icp.person_occupied == 0);
}

TEST_CASE("map-eval tells a reference pose that contradicts the scans from our errors") {
  Log log = scene::made_outward_log(25, 2);
  REQUIRE(log.reference_poses.size() == log.scans.size());
  const mapping::MappingOptions opt;
  const std::vector<mapping::Matcher> icp_only{mapping::Matcher::Odometry, mapping::Matcher::PlIcp};
  const auto clean = eval::evaluate_log(log, opt, icp_only);
  CHECK(clean.reference_suspect.empty());
  CHECK(clean.icp_gross_evidence.empty());
  // The reference's pose of scan 10 turned by 15 deg: pairs 10 and 11 now
  // disagree with the scans; the scans around them side with our ICP at
  // pair 10 (its pose alone), and pair 11 shares that pose.
  log.reference_poses[10].theta_rad += 15.0 * M_PI / 180.0;
  const auto bad = eval::evaluate_log(log, opt, icp_only);
  REQUIRE(bad.reference_suspect.size() == 2);
  CHECK(bad.reference_suspect[0] == 10);
  CHECK(bad.reference_suspect[1] == 11);
  REQUIRE(bad.icp_gross_evidence.size() == 2);
  CHECK(bad.icp_gross_evidence[0].estimate_pose_only);
  CHECK(bad.icp_gross_evidence[0].reference_wrong);
  CHECK(bad.icp_gross_evidence[0].reference.conflicts >= 2 * bad.icp_gross_evidence[0].estimate.conflicts + 20);
  CHECK(bad.icp_gross_evidence[1].same_pose_as_previous);
  CHECK(bad.methods[1].rpe1.gross_fraction > 0);
  CHECK(bad.icp_rpe1_reference_consistent.gross_fraction == 0);
  CHECK(bad.icp_rpe1_reference_consistent.pairs == bad.methods[1].rpe1.pairs - 2);
}

TEST_CASE("The free-space check sides with the true step, whichever trajectory holds it") {
  const Log log = scene::made_outward_log(25, 3);
  std::vector<Pose2> wrong = log.reference_poses;  // exact here
  // A trajectory whose step 11 -> 12 turned 12 deg too far (everything after
  // moves with it): the check finds the reference right and it wrong...
  const Pose2 turn(0, 0, 12.0 * M_PI / 180.0);
  const Pose2 at = wrong[11];
  for (std::size_t j = 12; j < wrong.size(); ++j) wrong[j] = at * turn * at.inverse() * wrong[j];
  const eval::PairEvidence e = eval::pair_free_space_evidence(log, wrong, 12);
  CHECK(e.estimate_wrong);
  CHECK(!e.reference_wrong);
  // ...and with the roles swapped, the reference wrong.
  Log swapped = log;
  swapped.reference_poses = wrong;
  const eval::PairEvidence s = eval::pair_free_space_evidence(swapped, log.reference_poses, 12);
  CHECK(s.reference_wrong);
  CHECK(!s.estimate_wrong);
  CHECK(!s.estimate_pose_only);  // fixed by the step replaced, not by pose 12 alone
  // The same trajectory on both sides: no conflict differs.
  const eval::PairEvidence same = eval::pair_free_space_evidence(log, log.reference_poses, 12);
  CHECK(same.reference.conflicts == same.estimate.conflicts);
  CHECK(!same.reference_wrong);
  CHECK(!same.estimate_wrong);
}
