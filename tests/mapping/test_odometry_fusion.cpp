#include <cmath>

#include <doctest/doctest.h>

#include "core/rng.hpp"
#include "experiments/mapping/made_scene.hpp"
#include "mapping/odometry_fusion.hpp"
#include "mapping/plicp.hpp"
#include "mapping/trajectory_builder.hpp"

using namespace tagalong;
using namespace tagalong::mapping;

namespace {
constexpr double kDeg = M_PI / 180.0;

Eigen::Matrix3d diag(double a, double b, double c) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m.diagonal() << a, b, c;
  return m;
}
}  // namespace

TEST_CASE("fuse_with_odometry takes a corridor's unseen direction from odometry and the seen ones from the match") {
  FusionOptions opt;
  opt.match_information_scale = 1.0;
  const Eigen::Matrix3d D = diag(1e-4, 1e-4, 1.0);  // odometry: 1 cm; its heading is never used
  const Pose2 odo(0.50, 0.00, 0.0);
  // x unseen by the match: odometry's x, the match's y and heading.
  const FusedStep f = fuse_with_odometry(Pose2(0.62, 0.01, 0.3 * kDeg), diag(1.0, 1e-8, 1e-8), odo, D, opt);
  REQUIRE(f.fused);
  CHECK(f.motion.x_m == doctest::Approx(0.50 + 0.12 * 1e-4 / (1.0 + 1e-4)).epsilon(1e-9));
  CHECK(f.motion.y_m == doctest::Approx(0.01 - 0.01 * 1e-8 / (1e-8 + 1e-4)).epsilon(1e-9));
  CHECK(f.motion.theta_rad == doctest::Approx(0.3 * kDeg).epsilon(1e-12));
  // Equal variances along x average; the fused variance halves.
  const FusedStep g = fuse_with_odometry(Pose2(0.52, 0, 0), diag(1e-4, 1e-6, 1e-8), odo, D, opt);
  CHECK(g.motion.x_m == doctest::Approx(0.51).epsilon(1e-12));
  CHECK(g.covariance(0, 0) == doctest::Approx(0.5e-4).epsilon(1e-9));
  // Only a share of the match's information counts: at 0.5 its variance
  // doubles, so x = 0.52 + 2/3 (0.50 - 0.52).
  FusionOptions half = opt;
  half.match_information_scale = 0.5;
  CHECK(fuse_with_odometry(Pose2(0.52, 0, 0), diag(1e-4, 1e-6, 1e-8), odo, D, half).motion.x_m ==
        doctest::Approx(0.52 - 0.02 * 2.0 / 3.0).epsilon(1e-12));
  // The heading stays the match's, even where the match correlates it with
  // x; the fused variance of x is still C_xx D_xx / (C_xx + D_xx).
  Eigen::Matrix3d C = diag(1e-4, 1e-6, 1e-6);
  C(0, 2) = C(2, 0) = 0.5e-6;
  const FusedStep h = fuse_with_odometry(Pose2(0.52, 0, 0.01), C, odo, D, opt);
  CHECK(h.motion.theta_rad == 0.01);
  CHECK(h.motion.x_m == doctest::Approx(0.51).epsilon(1e-12));
  CHECK(h.covariance(0, 0) == doctest::Approx(0.5e-4).epsilon(1e-9));
  CHECK(h.covariance(2, 2) == doctest::Approx(1e-6).epsilon(1e-9));
  // Beyond the gate (a wheel slip of 0.3 m against 1 cm), seen by a match
  // as well along x as across: the match alone.
  const FusedStep k = fuse_with_odometry(Pose2(0.80, 0, 0), diag(1e-4, 1e-4, 1e-8), odo, D, opt);
  CHECK_FALSE(k.fused);
  CHECK_FALSE(k.slid);
  CHECK(k.motion.x_m == 0.80);
  // No usable covariance: the match alone.
  CHECK_FALSE(fuse_with_odometry(Pose2(0.52, 0, 0), Eigen::Matrix3d::Constant(NAN), odo, D, opt).fused);
}

TEST_CASE("Beyond the gate, a match that slid along the direction it sees worst takes the odometry there") {
  // return_obstacle-2 (seed 2) scan 202 in numbers: the match claims 7 mm
  // along the corridor and 2.5 mm across, the odometry 1 mm; the match is
  // 5 cm ahead along the corridor (50 sigma) and 1 mm off across (0.4 sigma).
  FusionOptions opt;
  opt.match_information_scale = 1.0;
  opt.max_slip_fraction = 0;  // the slide rule alone (a 5 cm slip on 3.4 cm is beyond the slip bound: tested below)
  const Eigen::Matrix3d D = diag(1e-6, 1e-6, 1.0);
  const Pose2 odo(0.034, 0.0, 0.0);
  const Eigen::Matrix3d C = diag(0.007 * 0.007, 0.0025 * 0.0025, 1e-8);
  const FusedStep f = fuse_with_odometry(Pose2(0.084, 0.001, 0.2 * kDeg), C, odo, D, opt);
  CHECK_FALSE(f.fused);
  REQUIRE(f.slid);
  CHECK(f.motion.x_m == doctest::Approx(0.034).epsilon(1e-12));  // the odometry's length
  CHECK(f.motion.y_m == doctest::Approx(0.001).epsilon(1e-12));  // the match's across
  CHECK(f.motion.theta_rad == 0.2 * kDeg);                        // and its heading
  // Off: the match alone, as before.
  FusionOptions off = opt;
  off.slide_sd_ratio = 0;
  const FusedStep g = fuse_with_odometry(Pose2(0.084, 0.001, 0.2 * kDeg), C, odo, D, off);
  CHECK_FALSE(g.slid);
  CHECK(g.motion.x_m == 0.084);
  // Seen 2.8 times worse along than across: at a ratio of 3 it is no slide.
  FusionOptions three = opt;
  three.slide_sd_ratio = 3.0;
  CHECK_FALSE(fuse_with_odometry(Pose2(0.084, 0.001, 0), C, odo, D, three).slid);
  // Disagreeing across as well (3 cm, 9 sigma): one of the two is wrong
  // there too, not a slide: the match alone.
  const FusedStep h = fuse_with_odometry(Pose2(0.084, 0.03, 0), C, odo, D, opt);
  CHECK_FALSE(h.slid);
  CHECK(h.motion.y_m == 0.03);
  // A corridor along 30 deg: the weak direction is found from the
  // covariance, not the axes. Match = odometry + 6 cm along + 2 mm across:
  // odometry + 2 mm across.
  const double a = 30 * kDeg;
  const Eigen::Vector2d along(std::cos(a), std::sin(a)), across(-std::sin(a), std::cos(a));
  Eigen::Matrix3d R = diag(1e-8, 1e-8, 1e-8);
  R.topLeftCorner<2, 2>() = 0.008 * 0.008 * along * along.transpose() + 0.002 * 0.002 * across * across.transpose();
  const Eigen::Vector2d m = odo.translation() + 0.06 * along + 0.002 * across;
  const FusedStep r = fuse_with_odometry(Pose2(m.x(), m.y(), 0), R, odo, D, opt);
  REQUIRE(r.slid);
  const Eigen::Vector2d want = odo.translation() + 0.002 * across;
  CHECK(r.motion.x_m == doctest::Approx(want.x()).epsilon(1e-9));
  CHECK(r.motion.y_m == doctest::Approx(want.y()).epsilon(1e-9));
}

TEST_CASE("A match seen twice as badly along as across, beyond the gate, slid at the default ratio") {
  // paper_corridor-12 (seed 4) scan 257 in numbers: one 3 cm step from its
  // keyframe, the match 3.8 cm behind the odometry along the corridor and
  // 5 mm off across; it claims 6.4 mm along and 3.7 mm across, correlated
  // 0.38 (eigen sd 6.6 / 3.3 mm: 1.99 x), the odometry 0.7 mm. By hand: the
  // innovation nu = odometry - match = (38, 5.2) mm lies 5.9 mm across the
  // weak direction (strong eigenvector (-0.287, 0.958)), within the gate
  // there (12.6 mm), so the slid match is the odometry plus those 5.9 mm
  // across: (30.2, 0) + 5.9 mm x (-0.287, 0.958) = (28.5, 5.7) mm.
  FusionOptions opt;
  opt.match_information_scale = 1.0;
  opt.max_slip_fraction = 0;  // the slide rule alone
  REQUIRE(opt.slide_sd_ratio <= 1.99);
  const Pose2 odo(0.0302, 0.0, 0.0);
  const Eigen::Matrix3d D = diag(0.0007 * 0.0007, 0.0007 * 0.0007, 1.0);
  Eigen::Matrix3d C = diag(0.0064 * 0.0064, 0.0037 * 0.0037, 1e-8);
  C(0, 1) = C(1, 0) = 0.38 * 0.0064 * 0.0037;
  const Pose2 match(0.0302 - 0.038, -0.0052, 0.0);
  const FusedStep f = fuse_with_odometry(match, C, odo, D, opt);
  CHECK_FALSE(f.fused);
  REQUIRE(f.slid);
  CHECK(f.motion.x_m == doctest::Approx(0.0285).epsilon(0.01));
  CHECK(f.motion.y_m == doctest::Approx(0.0057).epsilon(0.03));
  // At 2 (the ratio before): the match alone, 3.8 cm off.
  FusionOptions two = opt;
  two.slide_sd_ratio = 2.0;
  const FusedStep g = fuse_with_odometry(match, C, odo, D, two);
  CHECK_FALSE(g.slid);
  CHECK(g.motion.x_m == match.x_m);
}

TEST_CASE("weak_direction finds a covariance's best and worst seen directions and their ratio") {
  // sd 8 mm along 30 deg, 2 mm across (4x): weak at 1.5 and 3.9, not at 4.1.
  const double a = 30 * kDeg;
  const Eigen::Vector2d along(std::cos(a), std::sin(a)), across(-std::sin(a), std::cos(a));
  const Eigen::Matrix2d C = 0.008 * 0.008 * along * along.transpose() + 0.002 * 0.002 * across * across.transpose();
  const WeakDirection w = weak_direction(C, 1.5);
  CHECK(w.weak);
  CHECK(std::abs(w.along.dot(along)) == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(std::abs(w.strong.dot(across)) == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(w.var_along == doctest::Approx(0.008 * 0.008).epsilon(1e-9));
  CHECK(w.var_strong == doctest::Approx(0.002 * 0.002).epsilon(1e-9));
  CHECK(weak_direction(C, 3.9).weak);
  CHECK_FALSE(weak_direction(C, 4.1).weak);
  CHECK_FALSE(weak_direction(C, 0).weak);  // 0: off
  // Equal both ways (a room's corner): never weak.
  CHECK_FALSE(weak_direction(Eigen::Matrix2d::Identity() * 1e-6, 1.0 + 1e-9).weak);
  CHECK_FALSE(weak_direction(Eigen::Matrix2d::Constant(NAN), 1.5).weak);
}

TEST_CASE("The keyframe filter composes odometry steps with standard deviations adding") {
  FusionOptions opt;  // 2 % + 0.1 mm per step; heading 0.1 deg/m + 0.02 deg per step
  KeyframeMotionFilter f(opt);
  f.reset();
  for (int i = 0; i < 10; ++i) f.predict(f.motion(), Pose2(0.1, 0, 0));
  CHECK(f.motion().x_m == doctest::Approx(1.0).epsilon(1e-12));
  // Straight along x: x and heading sd are the sums of the steps' sd.
  CHECK(std::sqrt(f.covariance()(0, 0)) == doctest::Approx(10 * (0.02 * 0.1 + 1e-4)).epsilon(1e-9));
  CHECK(std::sqrt(f.covariance()(2, 2)) == doctest::Approx(10 * (0.1 * 0.1 + 0.02) * kDeg).epsilon(1e-9));
  // The heading's error widens the lateral one beyond the steps' own.
  CHECK(f.covariance()(1, 1) > f.covariance()(0, 0) + 1e-7);
  // Updated by a match seeing everything but x: x stays near odometry's.
  const FusedStep u = f.update(Pose2(0.9, 0.001, 0), diag(1.0, 1e-8, 1e-8));
  REQUIRE(u.fused);
  CHECK(u.motion.x_m == doctest::Approx(1.0).epsilon(0.002));
  CHECK(u.motion.y_m == doctest::Approx(0.001).epsilon(0.01));
  CHECK(f.motion().x_m == u.motion.x_m);
  f.reset();
  CHECK(f.covariance().isZero());
}

TEST_CASE("PLICP's covariance is wide along a made corridor and narrow across it") {
  const auto s = scene::corridor_scene(80.0, 3.0);
  scene::ScanSpec spec;
  spec.noise_sigma_m = 0.01;
  Rng rng(2);
  const Pose2 a(0, -0.2, 0), truth(0.3, 0.05, 2 * kDeg);
  const ScanPoints ref = prepare_scan(scene::cast_scan(s, a, spec, &rng));
  const ScanPoints cur = prepare_scan(scene::cast_scan(s, a * truth, spec, &rng));
  const PlIcpResult r = match_plicp(ref, cur, truth);
  REQUIRE(r.ok);
  REQUIRE(r.degenerate);
  // At least the ratio that flags degeneracy (information share 0.02).
  CHECK(r.covariance(0, 0) > (1.0 / PlIcpOptions{}.degenerate_ratio) * r.covariance(1, 1));
  // Across the corridor: about residual^2 / (number of points) per wall pair.
  CHECK(std::sqrt(r.covariance(1, 1)) < 0.005);
  CHECK(std::sqrt(r.covariance(1, 1)) > 1e-4);
}

TEST_CASE("A match weak along a corridor and trailing there does not hold the filtered motion back") {
  // occlusion-2's first keyframe in miniature: 30 steps of 5 cm along x,
  // wheels good to 0.1 mm per step; each match against the keyframe sees y
  // and heading well (1 mm, 0.01 deg) but x weakly (sd 10 cm) and trails the
  // truth by 1 cm more every step. The filtered motion keeps the odometry's
  // length: its x error is a weak match's pull, bounded by the variance ratio.
  FusionOptions opt;
  opt.odometry_sigma_rel = 0.0;
  opt.match_information_scale = 1.0;
  KeyframeMotionFilter f(opt);
  f.reset();
  const Eigen::Matrix3d C = diag(0.1 * 0.1, 1e-3 * 1e-3, (0.01 * kDeg) * (0.01 * kDeg));
  double worst = 0;
  for (int k = 1; k <= 30; ++k) {
    f.predict(f.motion(), Pose2(0.05, 0, 0));
    const double truth = 0.05 * k;
    const FusedStep u = f.update(Pose2(truth - 0.01 * k, 0.0005, 0.0), C);
    REQUIRE(u.fused);
    worst = std::max(worst, std::abs(u.motion.x_m - truth));
  }
  // Step k's gain is about (k x 0.1 mm)^2 / (10 cm)^2 = 1e-6 k^2 toward a
  // match 1 cm x k off: the pulls add up to about 1e-8 sum k^3 = 2 mm by
  // k = 30, where the match alone trails by 0.3 m.
  CHECK(worst < 0.003);
  CHECK(worst > 0.001);
  CHECK(f.motion().y_m == doctest::Approx(0.0005).epsilon(0.01));  // the match's
}

TEST_CASE("Beyond the gate, a match implying a slip the wheels do not make gives way to the odometry") {
  // lookalike-11 (seed 6) scan 244 in numbers: 13.6 cm driven from the
  // keyframe, the match 13.75 cm short and 1.4 cm across, seen equally well
  // both ways (no slide). The bound: 0.75 x 13.6 + 1 cm = 11.2 cm < 13.8 cm:
  // the odometry's translation, the match's heading.
  FusionOptions opt;
  opt.match_information_scale = 1.0;
  const Pose2 odo(0.136, 0.0, 0.0);
  const Eigen::Matrix3d D = diag(0.001 * 0.001, 0.001 * 0.001, 1.0);
  const Eigen::Matrix3d C = diag(0.003 * 0.003, 0.003 * 0.003, 1e-8);
  const FusedStep f = fuse_with_odometry(Pose2(-0.0015, -0.014, 0.1 * kDeg), C, odo, D, opt);
  CHECK_FALSE(f.fused);
  REQUIRE(f.slid);
  CHECK(f.motion.x_m == 0.136);
  CHECK(f.motion.y_m == 0.0);
  CHECK(f.motion.theta_rad == 0.1 * kDeg);
  // 8 cm off (within 11.2 cm): a slip the wheels can make, the match alone.
  const FusedStep g = fuse_with_odometry(Pose2(0.056, 0.0, 0.0), C, odo, D, opt);
  CHECK_FALSE(g.slid);
  CHECK(g.motion.x_m == 0.056);
  // Off: the match alone.
  FusionOptions off = opt;
  off.max_slip_fraction = 0;
  CHECK(fuse_with_odometry(Pose2(-0.0015, -0.014, 0), C, odo, D, off).motion.x_m == -0.0015);
}
