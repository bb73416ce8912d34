#include <cmath>

#include <doctest/doctest.h>

#include "experiments/mapping/made_scene.hpp"
#include "mapping/pcl_icp.hpp"
#include "mapping/plicp.hpp"

using namespace tagalong;
using namespace tagalong::mapping;

namespace {
constexpr double kDeg = M_PI / 180.0;

double rot_err_deg(const Pose2& a, const Pose2& b) { return std::abs(wrap_angle(a.theta_rad - b.theta_rad)) / kDeg; }
double trans_err_m(const Pose2& a, const Pose2& b) { return (a.translation() - b.translation()).norm(); }

struct Pair {
  ScanPoints ref, cur;
};
Pair make_pair(const scene::MadeScene& s, const Pose2& ref_pose, const Pose2& cur_pose, std::uint64_t seed,
               int blank_from = -1, int blank_to = -1) {
  Rng rng(seed);
  scene::ScanSpec spec;
  spec.noise_sigma_m = 0.01;
  LaserScan a = scene::cast_scan(s, ref_pose, spec, &rng);
  LaserScan b = scene::cast_scan(s, cur_pose, spec, &rng);
  for (int i = blank_from; i >= 0 && i < blank_to; ++i) b.ranges_m[i] = NAN;  // partial overlap
  b.sanitize();
  return {prepare_scan(a), prepare_scan(b)};
}
}  // namespace

TEST_CASE("PLICP recovers a known rigid motion from a poor seed, with noise and partial overlap") {
  const auto s = scene::office_scene();
  const Pose2 ref_pose(0.0, 0.0, 0.0);
  const Pose2 truth(0.8, 0.3, 15 * kDeg);  // motion ref -> cur
  const Pair p = make_pair(s, ref_pose, ref_pose * truth, 7, 250, 330);
  const Pose2 seed(truth.x_m + 0.25, truth.y_m - 0.2, truth.theta_rad + 6 * kDeg);
  const PlIcpResult r = match_plicp(p.ref, p.cur, seed);
  REQUIRE(r.ok);
  CHECK(r.converged);
  CHECK_FALSE(r.degenerate);
  CHECK(trans_err_m(r.motion, truth) < 0.02);
  CHECK(rot_err_deg(r.motion, truth) < 0.2);
  CHECK(r.inlier_fraction > 0.6);  // 80 of 361 beams blanked, some walls unseen by the reference
  CHECK(r.residual_m < 0.02);
  // The seed itself is far off: the matcher did the work.
  CHECK(trans_err_m(seed, truth) > 0.3);
}

TEST_CASE("PLICP converges across a keyframe gap of 1 m and 20 deg with no odometry") {
  const auto s = scene::office_scene();
  const Pose2 ref_pose(-1.0, 0.5, -0.3);
  const Pose2 truth(1.0, 0.1, 20 * kDeg);
  const Pair p = make_pair(s, ref_pose, ref_pose * truth, 11);
  const PlIcpResult r = match_plicp(p.ref, p.cur, Pose2());
  REQUIRE(r.ok);
  CHECK(trans_err_m(r.motion, truth) < 0.03);
  CHECK(rot_err_deg(r.motion, truth) < 0.3);
}

TEST_CASE("PLICP flags the along-corridor direction as degenerate and keeps odometry there") {
  const auto s = scene::corridor_scene(80.0, 3.0);
  const Pose2 truth(0.5, 0.1, 3 * kDeg);
  const Pair p = make_pair(s, Pose2(0, -0.2, 0), Pose2(0, -0.2, 0) * truth, 3);
  const Pose2 seed(0.3, 0.0, 0.0);  // odometry: 0.2 m short along the corridor
  const PlIcpResult r = match_plicp(p.ref, p.cur, seed);
  REQUIRE(r.ok);
  CHECK(r.degenerate);
  // The weak direction is (nearly) pure x translation.
  CHECK(std::abs(r.degenerate_direction.x()) > 0.95);
  CHECK(r.information_eigenvalues(0) < 0.02 * r.information_eigenvalues(2));
  // Across the corridor and in heading the scans are matched...
  CHECK(std::abs(r.motion.y_m - truth.y_m) < 0.02);
  CHECK(rot_err_deg(r.motion, truth) < 0.3);
  // ...along it the result stays at the odometry seed.
  CHECK(std::abs(r.motion.x_m - seed.x_m) < 0.03);
  // A well-featured room is not flagged.
  const auto o = scene::office_scene();
  const Pair q = make_pair(o, Pose2(), Pose2(0.3, 0, 0.05), 5);
  const PlIcpResult ro = match_plicp(q.ref, q.cur, Pose2(0.25, 0.0, 0.0));
  REQUIRE(ro.ok);
  CHECK_FALSE(ro.degenerate);
}

TEST_CASE("PLICP reports failure on zero overlap and all-invalid scans and returns the seed") {
  scene::MadeScene a, b;
  a.add_room(0, 0, 4, 3);
  b.add_room(0, 0, 4, 3);
  const Pose2 seed(0.2, 0.0, 0.0);
  Rng rng(1);
  scene::ScanSpec spec;
  const ScanPoints ref = prepare_scan(scene::cast_scan(a, Pose2(1, 1.5, 0), spec, &rng));
  // The current scan sees only walls 10-14 m ahead, where the reference
  // (inside a 4 x 3 m room) has nothing.
  scene::MadeScene far;
  far.add_room(50, 50, 54, 53);
  scene::ScanSpec far_spec;
  far_spec.range_max_m = 20;
  const ScanPoints cur = prepare_scan(scene::cast_scan(far, Pose2(40, 51.5, 0), far_spec, &rng));
  const PlIcpResult r = match_plicp(ref, cur, seed);
  CHECK_FALSE(r.ok);
  CHECK_FALSE(r.failure.empty());
  CHECK(r.motion.x_m == seed.x_m);

  LaserScan bad = scene::cast_scan(a, Pose2(1, 1.5, 0), spec, &rng);
  for (auto& x : bad.ranges_m) x = NAN;
  bad.sanitize();
  const PlIcpResult r2 = match_plicp(ref, prepare_scan(bad), seed);
  CHECK_FALSE(r2.ok);
  CHECK(r2.motion.theta_rad == seed.theta_rad);
}

TEST_CASE("PCL ICP baseline with 2-D estimation recovers a small known motion") {
  PclIcpOptions popt;
  if (!popt.available()) {
    MESSAGE("SKIPPED: built without PCL");
    return;
  }
  const auto s = scene::office_scene();
  const Pose2 truth(0.3, -0.1, 4 * kDeg);
  const Pair p = make_pair(s, Pose2(), truth, 9);
  const PclIcpResult r = match_pcl_icp(p.ref, p.cur, Pose2(0.25, -0.05, 3 * kDeg), popt);
  REQUIRE(r.ok);
  CHECK(trans_err_m(r.motion, truth) < 0.05);
  CHECK(rot_err_deg(r.motion, truth) < 1.0);  // point-to-point on 1 cm noise: biased, but close
}

TEST_CASE("PLICP trimming by surface distance leaves no rotation bias driving along an off-centre corridor") {
  // A corridor 2 m wide, the robot 0.35 m off its centre line, stepping
  // 3.5 cm per scan (a 10 Hz log): the far wall parts are seen at grazing
  // angles, where a correct pair's point distance is large (beam spacing)
  // while its distance to the wall is not. The truth has no rotation: the
  // mean signed heading error over many noisy pairs is the matcher's bias,
  // which a trajectory adds up scan after scan.
  const auto s = scene::corridor_scene(80.0, 2.0);
  scene::ScanSpec spec;
  spec.noise_sigma_m = 0.01;
  spec.range_max_m = 30.0;
  const Pose2 truth(0.035, 0.0, 0.0);
  auto mean_signed_rot_deg = [&](bool by_surface) {
    PlIcpOptions opt;
    opt.trim_by_surface_distance = by_surface;
    Rng rng(11);
    double sum = 0;
    const int n = 40;
    for (int k = 0; k < n; ++k) {
      const Pose2 a(-10.0 + 0.035 * k, -0.35, 0.0);
      const ScanPoints ref = prepare_scan(scene::cast_scan(s, a, spec, &rng));
      const ScanPoints cur = prepare_scan(scene::cast_scan(s, a * truth, spec, &rng));
      const PlIcpResult r = match_plicp(ref, cur, truth, opt);
      REQUIRE(r.ok);
      sum += wrap_angle(r.motion.theta_rad - truth.theta_rad) / kDeg;
    }
    return sum / n;
  };
  const double by_surface = mean_signed_rot_deg(true), by_point = mean_signed_rot_deg(false);
  MESSAGE("mean signed heading error per pair: by surface distance " << by_surface << " deg, by point distance "
                                                                      << by_point << " deg");
  CHECK(std::abs(by_surface) < 0.003);  // < 0.3 deg over 100 scans
  CHECK(std::abs(by_point) > 2 * std::abs(by_surface));
}

TEST_CASE("prepare_scan: a wall point's surface reaches half-way to its neighbours, and not past the wall's end") {
  // A wall x = 2 m seen by a 1-deg scan; the beams hitting it are evenly
  // spaced in angle, so the spacing along the wall grows as 1/cos^2.
  LaserScan scan;
  scan.angle_min_rad = -30 * kDeg;
  scan.angle_increment_rad = 1 * kDeg;
  scan.range_max_m = 10.0f;
  for (int i = 0; i <= 60; ++i) {
    const double a = scan.angle_min_rad + i * scan.angle_increment_rad;
    scan.ranges_m.push_back(float(2.0 / std::cos(a)));
  }
  scan.sanitize();
  const ScanPoints sp = prepare_scan(scan);
  REQUIRE(sp.size() == 61);
  for (std::size_t k = 1; k + 1 < sp.size(); ++k) {
    REQUIRE(sp.has_normal[k]);
    // Tangent t = (-n.y, n.x) runs along the wall (+y or -y, whichever the normal's sign gives).
    const Eigen::Vector2d t(-sp.normal[k].y(), sp.normal[k].x());
    const double to_next = t.dot(sp.pts[k + 1] - sp.pts[k]), to_prev = t.dot(sp.pts[k - 1] - sp.pts[k]);
    const double pos = to_next > 0 ? to_next : to_prev, neg = to_next > 0 ? -to_prev : -to_next;
    CHECK(sp.reach_pos_m[k] == doctest::Approx(0.5 * pos).epsilon(1e-4));
    CHECK(sp.reach_neg_m[k] == doctest::Approx(0.5 * neg).epsilon(1e-4));
  }
  // The wall's last point reaches nowhere beyond the wall's end.
  const std::size_t e = sp.size() - 1;
  REQUIRE(sp.has_normal[e]);
  CHECK(std::min(sp.reach_pos_m[e], sp.reach_neg_m[e]) == 0.0f);
  CHECK(std::max(sp.reach_pos_m[e], sp.reach_neg_m[e]) > 0.0f);
}

TEST_CASE("PLICP reports the overlay score at its seed and its result when it built the score, else NaN") {
  const auto s = scene::office_scene();
  const Pose2 truth(0.5, 0.1, 8 * kDeg);
  const Pair p = make_pair(s, Pose2(), truth, 5);
  PlIcpOptions opt;
  const PlIcpResult good = match_plicp(p.ref, p.cur, truth, opt);  // a good first try: no hypotheses, no score
  REQUIRE(good.ok);
  CHECK(good.hypotheses_tried == 1);
  CHECK(std::isnan(good.seed_score));
  CHECK(std::isnan(good.match_score));
  opt.good_inlier_fraction = 1.01;  // every first try poor: rotation hypotheses compared by the score
  const Pose2 seed(0.5, 0.1, -4 * kDeg);
  const PlIcpResult r = match_plicp(p.ref, p.cur, seed, opt);
  REQUIRE(r.hypotheses_tried > 1);
  const ScanScoreField f(p.ref, opt.score);
  CHECK(r.seed_score == doctest::Approx(f.score(p.cur, seed)).epsilon(1e-12));
  CHECK(r.match_score == doctest::Approx(f.score(p.cur, r.motion)).epsilon(1e-12));
  CHECK(r.match_score > r.seed_score);  // 12 deg off the truth overlays worse
}
