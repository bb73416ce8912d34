#include <cmath>

#include <doctest/doctest.h>

#include "experiments/mapping/made_scene.hpp"
#include "mapping/scan_score.hpp"

using namespace tagalong;
using namespace tagalong::mapping;

namespace {
constexpr double kDeg = M_PI / 180.0;

ScanPoints points_at(const std::vector<Eigen::Vector2d>& pts) {
  ScanPoints sp;
  sp.pts = pts;
  sp.range_m.assign(pts.size(), 1.0f);
  return sp;
}
}  // namespace

TEST_CASE("correlative score: a point on a reference point scores 1, the kernel falls off as a Gaussian") {
  const ScanPoints ref = points_at({{1.0, 0.0}});
  ScanScoreOptions o;
  o.resolution_m = 0.01;
  o.sigma_m = 0.05;
  const ScanScoreField f(ref, o);
  // A current point at the origin of its frame, moved onto the reference point.
  const ScanPoints cur = points_at({{0.0, 0.0}});
  CHECK(f.score(cur, Pose2(1.0, 0.0, 0.0)) == doctest::Approx(1.0).epsilon(0.03));
  // 5 cm (one sigma) away: exp(-1/2) = 0.607, up to the 1 cm table cell.
  CHECK(f.score(cur, Pose2(1.05, 0.0, 0.0)) == doctest::Approx(std::exp(-0.5)).epsilon(0.1));
  // Beyond three sigma, or off the table: nothing.
  CHECK(f.score(cur, Pose2(1.2, 0.0, 0.0)) == 0.0);
  CHECK(f.score(cur, Pose2(-40.0, 3.0, 0.0)) == 0.0);
  // A wild or broken pose scores nothing (no overflow, no NaN).
  CHECK(f.score(cur, Pose2(1e300, -1e300, 0.0)) == 0.0);
  CHECK(f.score(cur, Pose2(NAN, 0.0, 0.0)) == 0.0);
  CHECK(f.score(cur, Pose2(1.0, 0.0, NAN)) == 0.0);
  // The mean over points: one on, one far.
  const ScanPoints two = points_at({{0.0, 0.0}, {5.0, 5.0}});
  CHECK(f.score(two, Pose2(1.0, 0.0, 0.0)) == doctest::Approx(0.5).epsilon(0.03));
}

TEST_CASE("correlative score peaks at the true motion of a made scan pair and tells a rotation 10 deg off apart") {
  const auto s = scene::office_scene();
  Rng rng(3);
  scene::ScanSpec spec;
  spec.noise_sigma_m = 0.01;
  const Pose2 truth(0.5, 0.2, 12 * kDeg);
  const ScanPoints ref = prepare_scan(scene::cast_scan(s, Pose2(), spec, &rng));
  const ScanPoints cur = prepare_scan(scene::cast_scan(s, truth, spec, &rng));
  const ScanScoreField f(ref);
  const double at_truth = f.score(cur, truth);
  CHECK(at_truth > 0.6);
  // A shift keeps the walls along it in place (the score drops by the share
  // of walls across it); a rotation moves every far point.
  for (const Pose2& off : {Pose2(0.1, 0, 0), Pose2(0, -0.1, 0)}) CHECK(f.score(cur, truth * off) < at_truth - 0.05);
  for (const Pose2& off : {Pose2(0, 0, 10 * kDeg), Pose2(0, 0, -10 * kDeg)})
    CHECK(f.score(cur, truth * off) < 0.5 * at_truth);
  // An empty reference scores nothing.
  CHECK(ScanScoreField(ScanPoints{}).score(cur, truth) == 0.0);
}
