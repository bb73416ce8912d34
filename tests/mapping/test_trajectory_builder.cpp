#include <cmath>

#include <doctest/doctest.h>

#include "experiments/mapping/made_scene.hpp"
#include "mapping/trajectory_builder.hpp"

using namespace tagalong;
using namespace tagalong::mapping;

namespace {
constexpr double kDeg = M_PI / 180.0;

// One scan of the office scene taken at `truth` (1 cm range noise), logged
// with odometry pose `odo`.
void add_office_scan(Log& log, const Pose2& truth, const Pose2& odo, Rng& rng) {
  static const auto s = scene::office_scene();
  scene::ScanSpec spec;
  spec.noise_sigma_m = 0.01;
  log.reference_poses.push_back(truth);
  log.scan_odometry.push_back(odo);
  log.scans.push_back(scene::cast_scan(s, truth, spec, &rng));
}

// A loop through the office scene: true poses, scans, and odometry that
// drifts (a gain error in heading and in distance).
Log made_log(int n, std::uint64_t seed) {
  Log log;
  log.info.name = "made";
  Rng rng(seed);
  Pose2 truth(-2.0, 0.0, 0.0), odo = truth;
  for (int k = 0; k < n; ++k) {
    if (k > 0) {
      const Pose2 step(0.5, 0.0, 12 * kDeg * std::sin(0.3 * k));
      truth = truth * step;
      odo = odo * Pose2(step.x_m * 1.05, 0.01, step.theta_rad * 1.1 + 0.5 * kDeg);
    }
    add_office_scan(log, truth, odo, rng);
  }
  return log;
}

double rot_err_deg(const Pose2& a, const Pose2& b) { return std::abs(wrap_angle(a.theta_rad - b.theta_rad)) / kDeg; }
}  // namespace

TEST_CASE("ICP corrects drifting odometry step by step on a made log") {
  const Log log = made_log(12, 3);
  const TrajectoryResult odo = build_trajectory(log, Matcher::Odometry);
  const TrajectoryResult icp = build_trajectory(log, Matcher::PlIcp);
  REQUIRE(icp.poses.size() == log.scans.size());
  CHECK(icp.pairs == log.scans.size() - 1);
  CHECK(icp.warnings.total() == 0);
  double e_odo = 0, e_icp = 0;
  for (std::size_t k = 1; k < log.scans.size(); ++k) {
    const Pose2 ref = log.reference_poses[k - 1].between(log.reference_poses[k]);
    e_odo += rot_err_deg(odo.increments[k], ref);
    e_icp += rot_err_deg(icp.increments[k], ref);
    CHECK((icp.increments[k].translation() - ref.translation()).norm() < 0.03);
  }
  CHECK(e_icp < e_odo / 5);
  CHECK(icp.ms_per_pair() > 0);
  // Right matches lay fewer points in seen-free space than the drifting
  // odometry: the free-space rule refuses none of them.
  MappingOptions fs;
  fs.match_free_space_margin = 10;
  const TrajectoryResult with_rule = build_trajectory(log, Matcher::PlIcp, fs);
  for (std::size_t k = 1; k < log.scans.size(); ++k) CHECK(with_rule.reports[k].failure != "match in seen-free space");
}

TEST_CASE("Bad input is counted and the builder carries on with odometry") {
  Log log = made_log(8, 5);
  for (auto& r : log.scans[3].ranges_m) r = NAN;  // all beams invalid
  log.scans[3].sanitize();
  log.scan_odometry[6].x_m += 50.0;  // an odometry jump into scan 6 (and back out of it at 7)
  const TrajectoryResult r = build_trajectory(log, Matcher::PlIcp);
  CHECK(r.warnings.bad_scans == 2);  // pairs 2-3 and 3-4
  CHECK(r.warnings.odometry_jumps == 2);
  CHECK(r.poses.size() == log.scans.size());
  for (const auto& p : r.poses) CHECK(std::isfinite(p.x_m));
  CHECK_FALSE(r.messages.empty());
  // The jump did not teleport the trajectory: ICP seeded with the last motion found the step.
  const Pose2 ref6 = log.reference_poses[5].between(log.reference_poses[6]);
  CHECK((r.increments[6].translation() - ref6.translation()).norm() < 0.05);

  Log no_odo = made_log(6, 7);
  no_odo.scan_odometry.clear();
  const TrajectoryResult r2 = build_trajectory(no_odo, Matcher::PlIcp);
  CHECK(r2.warnings.no_odometry == 1);
  const Pose2 ref2 = no_odo.reference_poses[1].between(no_odo.reference_poses[2]);
  CHECK((r2.increments[2].translation() - ref2.translation()).norm() < 0.05);

  Log empty;
  CHECK(build_trajectory(empty, Matcher::PlIcp).poses.empty());
  CHECK(build_trajectory(empty, Matcher::PclIcp).pairs == 0);
}

TEST_CASE("Scans are matched against the last keyframe, a new one after keyframe_trans_m") {
  // 0.1 m straight steps through the office scene (a 10 Hz log), exact odometry.
  Log log;
  Rng rng(11);
  for (int k = 0; k < 25; ++k) {
    const Pose2 truth(-2.0 + 0.1 * k, 0.2, 0.0);
    add_office_scan(log, truth, truth, rng);
  }
  MappingOptions opt;
  opt.keyframe_trans_m = 0.25;  // moved 0.3 m at the third scan after a keyframe
  const TrajectoryResult kf = build_trajectory(log, Matcher::PlIcp, opt);
  REQUIRE(kf.reports.size() == log.scans.size());
  for (std::size_t k = 1; k < log.scans.size(); ++k) {
    CHECK(kf.reports[k].matched);
    CHECK(kf.reports[k].reference_scan == 3 * ((k - 1) / 3));  // 0 0 0 3 3 3 6 ...
  }
  // Every pose within a few mm of the truth (the odometry frame starts at the truth).
  for (std::size_t k = 0; k < log.scans.size(); ++k) {
    CHECK((kf.poses[k].translation() - log.reference_poses[k].translation()).norm() < 0.01);
    CHECK(rot_err_deg(kf.poses[k], log.reference_poses[k]) < 0.2);
  }
  // Keyframes off (0, 0): every scan against the previous one.
  opt.keyframe_trans_m = 0;
  opt.keyframe_rot_deg = 0;
  const TrajectoryResult each = build_trajectory(log, Matcher::PlIcp, opt);
  for (std::size_t k = 1; k < log.scans.size(); ++k) CHECK(each.reports[k].reference_scan == k - 1);
  // A turn alone starts a keyframe too: 4 deg per scan, keyframe_rot_deg 10 -> every third scan.
  Log turn;
  for (int k = 0; k < 10; ++k) {
    const Pose2 truth(0.5, 0.3, 4.0 * kDeg * k);
    add_office_scan(turn, truth, truth, rng);
  }
  MappingOptions topt;
  topt.keyframe_trans_m = 10.0;
  const TrajectoryResult t = build_trajectory(turn, Matcher::PlIcp, topt);
  for (std::size_t k = 1; k < turn.scans.size(); ++k) CHECK(t.reports[k].reference_scan == 3 * ((k - 1) / 3));
}

TEST_CASE("A turn of the odometry on a weak overlay is refused: the step stays on odometry") {
  const Log log = made_log(8, 13);  // odometry off by 0.5 deg + 10 % per step in heading
  MappingOptions opt;
  opt.strong_match_residual_m = 0;         // no match counts as strong
  opt.weak_overlay_max_correction_deg = 0; // every turn of the odometry asks for the overlay...
  opt.weak_overlay_score = 1.01;           // ...which can never reach this (scores are <= 1)
  const TrajectoryResult r = build_trajectory(log, Matcher::PlIcp, opt);
  const TrajectoryResult odo = build_trajectory(log, Matcher::Odometry, opt);
  for (std::size_t k = 1; k < log.scans.size(); ++k) {
    CHECK_FALSE(r.reports[k].matched);
    CHECK(r.reports[k].failure == "large turn on a weak overlay");
    CHECK(r.poses[k].x_m == doctest::Approx(odo.poses[k].x_m));
    CHECK(r.poses[k].theta_rad == doctest::Approx(odo.poses[k].theta_rad));
  }
  CHECK(r.warnings.match_failed == log.scans.size() - 1);
  opt.weak_overlay_score = 0;  // off: ICP corrects the heading
  const TrajectoryResult on = build_trajectory(log, Matcher::PlIcp, opt);
  for (std::size_t k = 1; k < log.scans.size(); ++k) CHECK(on.reports[k].matched);
}

TEST_CASE("A poor match of the previous scan is kept when it overlays better than odometry, refused when not") {
  // Odometry exact but for one step where it misses 25 deg of the turn.
  // Every first try counts as poor here (good_inlier_fraction above 1), so
  // PLICP compares rotation hypotheses by the overlay score on every pair;
  // at the missed turn it finds the turn, which overlays far better than
  // the odometry's pose.
  Log log;
  Rng rng(21);
  Pose2 truth(-2.0, 0.0, 0.0), odo = truth;
  for (int k = 0; k < 7; ++k) {
    if (k > 0) {
      const Pose2 step(0.5, 0.0, k == 4 ? 28 * kDeg : 3 * kDeg);
      truth = truth * step;
      odo = odo * (k == 4 ? Pose2(0.5, 0.0, 3 * kDeg) : step);
    }
    add_office_scan(log, truth, odo, rng);
  }
  MappingOptions opt;
  opt.keyframe_trans_m = 0;  // every scan a keyframe: each pair is scan to previous scan
  opt.keyframe_rot_deg = 0;
  opt.strong_match_residual_m = 0;  // no match counts as strong...
  opt.weak_overlay_score = 0;       // ...and no other rule asks for the overlay
  opt.icp.good_inlier_fraction = 1.01;
  const TrajectoryResult kept = build_trajectory(log, Matcher::PlIcp, opt);
  REQUIRE(kept.reports[4].hypotheses > 1);
  CHECK(kept.reports[4].matched);
  const Pose2 ref4 = log.reference_poses[3].between(log.reference_poses[4]);
  CHECK(rot_err_deg(kept.increments[4], ref4) < 1.0);
  opt.poor_match_seed_score_margin = -1.01;  // below -1: always refused
  const TrajectoryResult refused = build_trajectory(log, Matcher::PlIcp, opt);
  CHECK_FALSE(refused.reports[4].matched);
  CHECK(refused.reports[4].failure == "poor match overlays worse than odometry");
  CHECK(rot_err_deg(refused.increments[4], ref4) == doctest::Approx(25.0).epsilon(1e-6));
  // The match that found the missed turn lays fewer points in seen-free
  // space than the odometry: the free-space rule keeps it too.
  opt.poor_match_seed_score_margin = 0;  // the default
  opt.match_free_space_margin = 10;
  const TrajectoryResult free_kept = build_trajectory(log, Matcher::PlIcp, opt);
  CHECK(free_kept.reports[4].matched);
  CHECK(rot_err_deg(free_kept.increments[4], ref4) < 1.0);
  opt.match_free_space_margin = -1;
  opt.poor_match_seed_score_margin = -1.01;
  // The rule asks only poor matches: with the usual good_inlier_fraction
  // no first try here is poor and nothing is refused.
  opt.icp.good_inlier_fraction = PlIcpOptions{}.good_inlier_fraction;
  const TrajectoryResult usual = build_trajectory(log, Matcher::PlIcp, opt);
  for (std::size_t k = 1; k < log.scans.size(); ++k) CHECK(usual.reports[k].matched);
}

TEST_CASE("A logged turn beyond the jump bound seeds its step, untrusted") {
  // Odometry exact; step 4 turns 100 deg on the spot (odometry_jump_deg 90).
  Log log;
  Rng rng(31);
  Pose2 truth(-2.0, 0.0, 0.0);
  for (int k = 0; k < 7; ++k) {
    if (k > 0) truth = truth * (k == 4 ? Pose2(0.1, 0.0, 100 * kDeg) : Pose2(0.3, 0.0, 2 * kDeg));
    add_office_scan(log, truth, truth, rng);
  }
  const TrajectoryResult r = build_trajectory(log, Matcher::PlIcp);
  CHECK(r.warnings.odometry_jumps == 1);
  const Pose2 ref4 = log.reference_poses[3].between(log.reference_poses[4]);
  CHECK(rot_err_deg(r.increments[4], ref4) < 1.0);
  CHECK((r.increments[4].translation() - ref4.translation()).norm() < 0.05);
  // A jump in translation too is seeded with the last motion, as before:
  // the 100 deg turn is then beyond the rotation hypotheses.
  log.scan_odometry[4].x_m += 50.0;
  for (std::size_t k = 5; k < log.scan_odometry.size(); ++k) log.scan_odometry[k].x_m += 50.0;
  const TrajectoryResult far = build_trajectory(log, Matcher::PlIcp);
  CHECK(far.warnings.odometry_jumps == 1);
  CHECK(rot_err_deg(far.increments[4], ref4) > 50.0);
}

TEST_CASE("Passing a place again, keyframes are placed by a virtual scan of the old keyframes near it") {
  // A 3 m x 2 m loop in 0.1 m steps and 10 deg turns, then 1.5 m along its
  // first side again, facing the same way; the odometry's heading drifts
  // 0.05 deg per step.
  Log log;
  Rng rng(41);
  Pose2 truth(-2.0, -1.0, 0.0), odo = truth;
  std::vector<Pose2> steps;
  for (int side = 0; side < 4; ++side) {
    for (int i = 0; i < (side % 2 ? 20 : 30); ++i) steps.emplace_back(0.1, 0.0, 0.0);
    for (int i = 0; i < 9; ++i) steps.emplace_back(0.0, 0.0, 10 * kDeg);
  }
  const std::size_t loop_end = steps.size();
  for (int i = 0; i < 15; ++i) steps.emplace_back(0.1, 0.0, 0.0);
  add_office_scan(log, truth, odo, rng);
  for (const Pose2& st : steps) {
    truth = truth * st;
    odo = odo * Pose2(st.x_m, st.y_m, st.theta_rad + 0.05 * kDeg);
    add_office_scan(log, truth, odo, rng);
  }
  MappingOptions opt;
  opt.revisit.min_path_m = 4.0;  // beyond radius_m (3 m): a straight way never counts as passed before
  const TrajectoryResult on = build_trajectory(log, Matcher::PlIcp, opt);
  CHECK(on.revisits > 0);
  std::size_t on_first_side = 0;
  for (std::size_t k = loop_end; k < log.scans.size(); ++k)
    if (on.reports[k].revisited_scan >= 0 && on.reports[k].revisited_scan <= 30) ++on_first_side;
  CHECK(on_first_side > 0);  // the second pass of the first side placed by the first
  for (std::size_t k = 0; k < log.scans.size(); ++k) {
    const Pose2 e = log.reference_poses[0].between(log.reference_poses[k]).inverse() * on.poses[0].between(on.poses[k]);
    CHECK(e.translation().norm() < 0.05);
    CHECK(std::abs(e.theta_rad) < 0.5 * kDeg);
  }
  // Bounds nothing can meet: no keyframe placed, the trajectory exactly as without.
  opt.revisit.max_correction_m = 1e-9;
  const TrajectoryResult bounded = build_trajectory(log, Matcher::PlIcp, opt);
  opt.revisit.min_path_m = -1;
  const TrajectoryResult off = build_trajectory(log, Matcher::PlIcp, opt);
  CHECK(bounded.revisits == 0);
  CHECK(off.revisits == 0);
  for (std::size_t k = 0; k < log.scans.size(); ++k) {
    CHECK(bounded.poses[k].x_m == off.poses[k].x_m);
    CHECK(bounded.poses[k].theta_rad == off.poses[k].theta_rad);
  }
}

TEST_CASE("The translation bound on a correction grows with the odometry's step") {
  // made_log's odometry is 5 % long and drifts 1 cm sideways per 0.5 m step:
  // the matches correct it by 2.5-3 cm per step.
  const Log log = made_log(8, 17);
  MappingOptions opt;
  opt.keyframe_trans_m = 0;  // scan to previous scan: the seed is the odometry step
  opt.keyframe_rot_deg = 0;
  opt.max_correction_base_m = 0.01;
  opt.max_correction_per_m = 0.0;  // bound 1 cm: every correction is beyond it
  const TrajectoryResult tight = build_trajectory(log, Matcher::PlIcp, opt);
  for (std::size_t k = 1; k < log.scans.size(); ++k) {
    CHECK_FALSE(tight.reports[k].matched);
    CHECK(tight.reports[k].failure == "correction beyond bounds");
  }
  opt.max_correction_per_m = 0.1;  // bound 1 cm + 0.1 x 0.525 m = 6.3 cm: every correction within it
  const TrajectoryResult loose = build_trajectory(log, Matcher::PlIcp, opt);
  for (std::size_t k = 1; k < log.scans.size(); ++k) CHECK(loose.reports[k].matched);
}

TEST_CASE("turned_odometry_seed turns the odometry's translation by half its heading error") {
  // Truth: an arc of radius 1 m turned 60 deg; chord length 1 m at 30 deg.
  const Pose2 truth(std::sin(60 * kDeg), 1.0 - std::cos(60 * kDeg), 60 * kDeg);
  // The odometry got the turn as 20 deg but the length right: its chord
  // points 10 deg ahead.
  const Pose2 odo(std::cos(10 * kDeg), std::sin(10 * kDeg), 20 * kDeg);
  const Pose2 s = turned_odometry_seed(odo, truth.theta_rad);
  CHECK(s.x_m == doctest::Approx(truth.x_m).epsilon(1e-12));
  CHECK(s.y_m == doctest::Approx(truth.y_m).epsilon(1e-12));
  CHECK(s.theta_rad == doctest::Approx(truth.theta_rad).epsilon(1e-12));
  // No heading error: the odometry itself.
  const Pose2 same = turned_odometry_seed(odo, odo.theta_rad);
  CHECK(same.x_m == doctest::Approx(odo.x_m).epsilon(1e-12));
  CHECK(same.y_m == doctest::Approx(odo.y_m).epsilon(1e-12));
}

TEST_CASE("A box that appeared between the passes leaves the revisit match to the static world") {
  // A corridor 2 m wide along x from x = 0 (end wall) to x = 10 (end wall),
  // like return_obstacle: out from x = 1 to 8 facing +x, a turn on the spot,
  // back to x = 1 facing -x, with a box (0.5 x 0.4 m) standing on the way
  // back at x = 3.75-4.25 that the outward pass saw through. Odometry and
  // scans are exact: every keyframe is where it should be. The box's points
  // lie in the old keyframes' seen-free space and are left out of the
  // revisit match (revisit.changed_margin_m); the walls are not, and the
  // keyframes of the way back are still placed by the old ones, within
  // 2 mm. (return_obstacle-9, seed 5, where the box's face pulled a revisit
  // 4 cm along the corridor, has range noise and drift this scene lacks:
  // here the match is right either way.)
  scene::MadeScene out;
  out.walls.push_back({{0, -1}, {10, -1}});
  out.walls.push_back({{0, 1}, {10, 1}});
  out.walls.push_back({{0, -1}, {0, 1}});
  out.walls.push_back({{10, -1}, {10, 1}});
  scene::MadeScene back = out;
  back.add_box(3.75, -0.2, 4.25, 0.2);
  scene::ScanSpec spec;
  spec.range_max_m = 30.0;
  Log log;
  std::vector<Pose2> truth;
  for (int i = 0; i <= 70; ++i) truth.emplace_back(1.0 + 0.1 * i, 0.6, 0.0);  // along the left side, clear of the box
  for (int i = 1; i <= 18; ++i) truth.emplace_back(8.0, 0.6, 10 * kDeg * i);
  for (int i = 1; i <= 70; ++i) truth.emplace_back(8.0 - 0.1 * i, 0.6, M_PI);
  const std::size_t way_back = 71 + 18;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    log.reference_poses.push_back(truth[k]);
    log.scan_odometry.push_back(truth[k]);
    log.scans.push_back(scene::cast_scan(k < way_back ? out : back, truth[k], spec));
  }
  MappingOptions opt;
  REQUIRE(opt.revisit.changed_margin_m > 0);
  const TrajectoryResult t = build_trajectory(log, Matcher::PlIcp, opt);
  std::size_t placed = 0;
  for (std::size_t k = way_back; k < truth.size(); ++k) {
    placed += t.reports[k].revisited_scan >= 0;
    const Pose2 e = truth[0].between(truth[k]).inverse() * t.poses[0].between(t.poses[k]);
    CHECK(e.translation().norm() < 0.002);
  }
  CHECK(placed >= 3);
}

TEST_CASE("A revisit in a featureless corridor corrects across it, not along it") {
  // Two walls 2 m apart along x, 40 m long (their ends out of reach): out
  // from x = 1 to 8 at y = 0.3 facing +x, a turn on the spot, back facing -x.
  // The way back's odometry drifts 2 mm per 0.1 m step to the right of its
  // heading (+y world) and 2 mm per step short (6.8 cm by x = 6.5). The
  // revisits see the same walls as the outward pass: they pull the way
  // back's y toward the outward pass's, and leave the length where the
  // keyframe chain had it. (In these exact scans PLICP's degeneracy test
  // already keeps the length; where noisy wall normals claim information
  // along the corridor, weak_direction (test_odometry_fusion.cpp) takes it
  // out.)
  const scene::MadeScene s = scene::corridor_scene(40.0, 2.0);
  scene::ScanSpec spec;
  spec.range_max_m = 8.0;
  Log log;
  std::vector<Pose2> truth;
  for (int i = 0; i <= 70; ++i) truth.emplace_back(1.0 + 0.1 * i, 0.3, 0.0);
  for (int i = 1; i <= 18; ++i) truth.emplace_back(8.0, 0.3, 10 * kDeg * i);
  for (int i = 1; i <= 70; ++i) truth.emplace_back(8.0 - 0.1 * i, 0.3, M_PI);
  const std::size_t way_back = 71 + 18;
  Pose2 odo = truth[0];
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (k > 0) {
      Pose2 st = truth[k - 1].between(truth[k]);
      if (k >= way_back) st = Pose2(st.x_m - 0.002, st.y_m - 0.002, st.theta_rad);
      odo = odo * st;
    }
    log.reference_poses.push_back(truth[k]);
    log.scan_odometry.push_back(odo);
    log.scans.push_back(scene::cast_scan(s, truth[k], spec));
  }
  MappingOptions opt;
  REQUIRE(opt.revisit.min_path_m > 0);
  const TrajectoryResult on = build_trajectory(log, Matcher::PlIcp, opt);
  opt.revisit.min_path_m = -1;
  const TrajectoryResult off = build_trajectory(log, Matcher::PlIcp, opt);
  std::size_t placed = 0;
  double y_on = 0, y_off = 0;
  for (std::size_t k = way_back; k < truth.size(); ++k) {
    CHECK(std::abs(on.poses[k].x_m - off.poses[k].x_m) < 1e-4);
    y_on = std::max(y_on, std::abs(on.poses[k].y_m - 0.3));
    y_off = std::max(y_off, std::abs(off.poses[k].y_m - 0.3));
    placed += on.reports[k].revisited_scan >= 0;
  }
  CHECK(placed >= 3);
  CHECK(y_off > 0.004);      // the keyframe chain's across error...
  CHECK(y_on < 0.6 * y_off); // ...pulled back by the revisits
}
