#include <cmath>

#include <doctest/doctest.h>

#include "core/error.hpp"
#include "tracking/fusion.hpp"

using namespace tagalong;
using namespace tagalong::tracking;

namespace {
// Points 1 m apart, so that d_a = 50 mm sums each point with itself only.
std::vector<Eigen::Vector2d> spaced(std::size_t n) {
  std::vector<Eigen::Vector2d> xy;
  for (std::size_t i = 0; i < n; ++i) xy.emplace_back(double(i), 0.0);
  return xy;
}
}  // namespace

TEST_CASE("PCA fusion matches a hand-computed 3x3 case") {
  // L = H = (1,-1,1,-1) + offsets and scales, C = (1,1,-1,-1): after
  // standardisation VL = VH = (1,-1,1,-1), VC = (1,1,-1,-1), VL.VC = 0, so
  // Sigma = [[1,1,0],[1,1,0],[0,0,1]]: lambda = 2, (alpha,beta,gamma) =
  // (1,1,0)/sqrt 2 and V = sqrt 2 VL + 2 sqrt 2.
  const std::vector<std::array<double, 3>> raw = {
      {10, 5, 0.9}, {6, 1, 0.9}, {10, 5, 0.1}, {6, 1, 0.1}};
  const auto r = fuse(spaced(4), raw, CueSet::parse("L+H+C"), 0.05);
  CHECK(r.lambda == doctest::Approx(2.0));
  CHECK(r.coeff[0] == doctest::Approx(1 / std::sqrt(2.0)));
  CHECK(r.coeff[1] == doctest::Approx(1 / std::sqrt(2.0)));
  CHECK(std::abs(r.coeff[2]) < 1e-9);
  const double VL[] = {1, -1, 1, -1}, VC[] = {1, 1, -1, -1};
  for (int i = 0; i < 4; ++i) {
    CHECK(r.VL[std::size_t(i)] == doctest::Approx(VL[i]));
    CHECK(r.VH[std::size_t(i)] == doctest::Approx(VL[i]));
    CHECK(r.VC[std::size_t(i)] == doctest::Approx(VC[i]));
    CHECK(r.V[std::size_t(i)] == doctest::Approx(std::sqrt(2.0) * VL[i] + 2 * std::sqrt(2.0)));
  }
}

TEST_CASE("PCA fusion zeroes a negative coefficient and reduces to fewer cues with the same code") {
  // VL = (1,1,-1,-1)... with H anti-correlated to L in part: L=(2,1,0,-3),
  // H=(2,1,0,-3) and C=-(L) would make the eigenvector (1,1,-1)/sqrt 3
  // with lambda 3; the C component is then set to 0.
  const std::vector<std::array<double, 3>> raw = {{2, 2, -2}, {1, 1, -1}, {0, 0, 0}, {-3, -3, 3}};
  const auto r = fuse(spaced(4), raw, CueSet::parse("L+H+C"), 0.05);
  CHECK(r.lambda == doctest::Approx(3.0));
  CHECK(r.coeff[0] == doctest::Approx(1 / std::sqrt(3.0)));
  CHECK(r.coeff[1] == doctest::Approx(1 / std::sqrt(3.0)));
  CHECK(r.coeff[2] == 0.0);
  for (std::size_t i = 0; i < 4; ++i)
    CHECK(r.V[i] == doctest::Approx(2 / std::sqrt(3.0) * r.VL[i] + 2 * std::sqrt(3.0)));
  // One cue: Sigma = [1], V = VL + 2; the other cues' values are ignored.
  const auto one = fuse(spaced(4), raw, CueSet::parse("L"), 0.05);
  CHECK(one.lambda == doctest::Approx(1.0));
  CHECK(one.coeff[0] == doctest::Approx(1.0));
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(one.V[i] == doctest::Approx(one.VL[i] + 2));
    CHECK(one.VC[i] == 0.0);
  }
  // Two uncorrelated cues (L, C of the first case): lambda 1, each one alone
  // would be a principal axis; the result must still be one of them.
  const std::vector<std::array<double, 3>> lc = {{1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1}};
  const auto two = fuse(spaced(4), lc, CueSet::parse("L+C"), 0.05);
  CHECK(two.lambda == doctest::Approx(1.0));
  CHECK(two.coeff[0] * two.coeff[0] + two.coeff[2] * two.coeff[2] == doctest::Approx(1.0));
}

TEST_CASE("PCA fusion reads the agreement component when two cues disagree") {
  // Over 4 points a = (1,1,-1,-1) and b = (1,-1,1,-1) are orthonormal in the
  // population sense (mean 0, sd 1, a.b = 0). L = 3 + 2a standardises to
  // VL = a, C = 0.5 + 0.1 (-0.6 a + 0.8 b) to VC = -0.6 a + 0.8 b =
  // (0.2, -1.4, 1.4, -0.2): correlation -0.6, Sigma = [[1, -0.6], [-0.6, 1]].
  // Its first component (1, -1)/sqrt 2 (lambda 1.6) is a contrast: it carries
  // none of the variance of VL + VC (share 1.6 * 0^2 = 0), the component
  // (1, 1)/sqrt 2 (lambda 0.4) all of it (share 0.4 * 2 = 0.8). So V =
  // (VL + VC)/sqrt 2 + 2 sqrt 0.4.
  const double a[] = {1, 1, -1, -1}, b[] = {1, -1, 1, -1};
  std::vector<std::array<double, 3>> raw;
  for (int i = 0; i < 4; ++i) raw.push_back({3 + 2 * a[i], 0, 0.5 + 0.1 * (-0.6 * a[i] + 0.8 * b[i])});
  const auto r = fuse(spaced(4), raw, CueSet::parse("L+C"), 0.05);
  CHECK(r.lambda == doctest::Approx(0.4));
  CHECK(r.coeff[0] == doctest::Approx(1 / std::sqrt(2.0)));
  CHECK(r.coeff[1] == 0.0);
  CHECK(r.coeff[2] == doctest::Approx(1 / std::sqrt(2.0)));
  const double VC[] = {0.2, -1.4, 1.4, -0.2};
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(r.VC[i] == doctest::Approx(VC[i]));
    CHECK(r.V[i] == doctest::Approx((a[i] + VC[i]) / std::sqrt(2.0) + 2 * std::sqrt(0.4)));
  }
  // As printed (the first component), the sign is arbitrary and zeroing
  // keeps exactly one of the two cues.
  const auto f = fuse(spaced(4), raw, CueSet::parse("L+C"), 0.05, FusionAxis::kFirst);
  CHECK(f.lambda == doctest::Approx(1.6));
  CHECK(std::max(f.coeff[0], f.coeff[2]) == doctest::Approx(1 / std::sqrt(2.0)));
  CHECK(std::min(f.coeff[0], f.coeff[2]) == 0.0);

  // 3x3: H = 7 + c with c = (1,-1,-1,1) (orthonormal to a and b) agrees with
  // neither, so Sigma = [[1, 0, -0.6], [0, 1, 0], [-0.6, 0, 1]]: components
  // (1,0,-1)/sqrt 2 (lambda 1.6, share 0), (0,1,0) (lambda 1, share 1) and
  // (1,0,1)/sqrt 2 (lambda 0.4, share 0.8). H, the one cue that contradicts
  // neither, carries the most agreement: V = VH + 2.
  const double c[] = {1, -1, -1, 1};
  for (int i = 0; i < 4; ++i) raw[std::size_t(i)][1] = 7 + c[i];
  const auto t = fuse(spaced(4), raw, CueSet::parse("L+H+C"), 0.05);
  CHECK(t.lambda == doctest::Approx(1.0));
  CHECK(std::abs(t.coeff[0]) < 1e-9);
  CHECK(t.coeff[1] == doctest::Approx(1.0));
  CHECK(std::abs(t.coeff[2]) < 1e-9);
  for (std::size_t i = 0; i < 4; ++i) CHECK(t.V[i] == doctest::Approx(c[i] + 2));
  // When H instead agrees with L (H = L), Sigma = [[1,1,-0.6],[1,1,-0.6],
  // [-0.6,-0.6,1]]. With v = (1, 1, t): 0.6 t^2 - t - 1.2 = 0, so the first
  // component is (1, 1, -0.808) (lambda 2.485, share 2.485 * 1.192^2 / 2.653
  // = 1.33), the next (1, 1, 2.475) (lambda 0.515, share 1.27): mixed in sign,
  // the first still carries the most of the sum's variance, so agreement and
  // first coincide and C's negative loading is zeroed as Eq. 17 says.
  for (int i = 0; i < 4; ++i) raw[std::size_t(i)][1] = 3 + 2 * a[i];
  const auto g = fuse(spaced(4), raw, CueSet::parse("L+H+C"), 0.05);
  const auto g1 = fuse(spaced(4), raw, CueSet::parse("L+H+C"), 0.05, FusionAxis::kFirst);
  CHECK(g.lambda == doctest::Approx(2.485).epsilon(1e-3));
  CHECK(g.lambda == doctest::Approx(g1.lambda));
  CHECK(g.coeff[2] == 0.0);
  CHECK(g.coeff[0] == doctest::Approx(g.coeff[1]));
  CHECK(g.coeff[0] == doctest::Approx(g1.coeff[0]));
}

TEST_CASE("Neighbourhood averages within d_a and unavailable values") {
  // Points 0 and 1 are 30 mm apart (summed together), point 2 and 3 far.
  const std::vector<Eigen::Vector2d> xy = {{0, 0}, {0.03, 0}, {1, 0}, {2, 0}};
  const std::vector<std::array<double, 3>> raw = {{1, NAN, 0}, {3, NAN, 0}, {0, NAN, 0}, {0, NAN, 0}};
  const auto r = fuse(xy, raw, CueSet::parse("L+H"), 0.05);
  // Ls = (2, 2, 0, 0) (points 0 and 1 average to 2): mean 1, sd 1 -> VL =
  // (1, 1, -1, -1); H unavailable
  // everywhere is constant and standardises to 0.
  CHECK(r.VL[0] == doctest::Approx(1.0));
  CHECK(r.VL[1] == doctest::Approx(1.0));
  CHECK(r.VL[2] == doctest::Approx(-1.0));
  for (double v : r.VH) CHECK(v == 0.0);
  CHECK(r.lambda == doctest::Approx(1.0));
}

TEST_CASE("Cue sets parse and print; the seven subsets") {
  CHECK(CueSet::parse("L+H+C").count() == 3);
  CHECK(CueSet::parse("H+C").name() == "H+C");
  CHECK_THROWS_AS(CueSet::parse("L+X"), InputError);
  CHECK_THROWS_AS(CueSet::parse(""), InputError);
  CHECK_THROWS_AS(CueSet::parse("L+L"), InputError);
  CHECK_THROWS_AS(CueSet::parse("L+"), InputError);
  const auto all = CueSet::all_subsets();
  REQUIRE(all.size() == 7);
  CHECK(all[6].name() == "L+H+C");
}

TEST_CASE("Statistics over the observed points: stand-ins outside the camera are not evidence") {
  // Points 0-3 are in the camera: L = (2,0,2,0), C = (.9,.1,.9,.1), so VL =
  // VC = (1,-1,1,-1) and the cues agree fully: Sigma = [[1,1],[1,1]], lambda
  // = 2, V = (VL + VC)/sqrt 2 + 2 sqrt 2. Points 4-7 are outside it (C
  // unavailable, stand-in = the lowest C, 0.1), L = (2,0,2,0) again.
  std::vector<std::array<double, 3>> raw = {{2, NAN, 0.9}, {0, NAN, 0.1}, {2, NAN, 0.9}, {0, NAN, 0.1}};
  for (int i = 0; i < 4; ++i) raw.push_back({i % 2 ? 0.0 : 2.0, NAN, NAN});
  const auto obs = fuse(spaced(8), raw, CueSet::parse("L+C"), 0.05, FusionAxis::kAgreement, FusionStats::kObserved);
  CHECK(obs.stat_points == 4);
  CHECK(obs.lambda == doctest::Approx(2.0));
  CHECK(obs.coeff[0] == doctest::Approx(1 / std::sqrt(2.0)));
  CHECK(obs.coeff[2] == doctest::Approx(1 / std::sqrt(2.0)));
  CHECK(obs.V[0] == doctest::Approx(3 * std::sqrt(2.0)));
  // Outside: VL = 1, VC = (0.1 - 0.5) / 0.4 = -1 (still the lowest C).
  CHECK(obs.VC[4] == doctest::Approx(-1.0));
  CHECK(obs.V[4] == doctest::Approx(2 * std::sqrt(2.0)));
  // Over every point the stand-ins enter: C = (.9,.1,.9,.1,.1,.1,.1,.1) has
  // mean 0.3 and deviation sqrt 0.12, VC = (sqrt 3, -1/sqrt 3, ...), and the
  // correlation with VL is mean(VL VC) = 1/sqrt 3: lambda = 1 + 1/sqrt 3.
  const auto all = fuse(spaced(8), raw, CueSet::parse("L+C"), 0.05, FusionAxis::kAgreement, FusionStats::kAll);
  CHECK(all.stat_points == 8);
  CHECK(all.VC[0] == doctest::Approx(std::sqrt(3.0)));
  CHECK(all.lambda == doctest::Approx(1 + 1 / std::sqrt(3.0)));
  CHECK_THROWS_AS(parse_fusion_stats("some"), InputError);
  CHECK(parse_fusion_stats("all") == FusionStats::kAll);
}

TEST_CASE("Rank scale: normal scores, ties at their average rank; a long tail no longer decides") {
  CHECK(inverse_normal_cdf(0.5) == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(inverse_normal_cdf(0.975) == doctest::Approx(1.959964).epsilon(1e-6));
  CHECK(inverse_normal_cdf(0.125) == doctest::Approx(-1.150349).epsilon(1e-6));
  CHECK(inverse_normal_cdf(0.001) == doctest::Approx(-3.090232).epsilon(1e-6));
  // (5, 5, 1, 9): ranks (2.5, 2.5, 1, 4), p = (.5, .5, .125, .875).
  const Eigen::VectorXd ns = normal_scores(Eigen::Vector4d(5, 5, 1, 9));
  CHECK(ns(0) == 0.0);
  CHECK(ns(1) == 0.0);
  CHECK(ns(2) == doctest::Approx(-1.150349).epsilon(1e-6));
  CHECK(ns(3) == doctest::Approx(1.150349).epsilon(1e-6));
  // Standardised, (0, 0, -a, a) becomes (0, 0, -sqrt 2, sqrt 2) whatever a is.
  const std::vector<std::array<double, 3>> one = {{5, 0, 0}, {5, 0, 0}, {1, 0, 0}, {9, 0, 0}};
  const auto r1 = fuse(spaced(4), one, CueSet::parse("L"), 0.05, FusionAxis::kAgreement, FusionStats::kAll,
                       FusionScale::kRanks);
  CHECK(r1.VL[2] == doctest::Approx(-std::sqrt(2.0)));
  CHECK(r1.VL[3] == doctest::Approx(std::sqrt(2.0)));
  CHECK(r1.V[3] == doctest::Approx(std::sqrt(2.0) + 2));
  // L = (1, 2, 3, 4) and H = (0, 0.1, 0.2, 50) order the points alike: on
  // ranks VL = VH, a correlation of 1, lambda = 2 and equal weights. On
  // moments H's tail (one point 1.73 deviations up, the rest about -0.58) makes the
  // correlation 0.7767 (VH = (-0.582, -0.577, -0.573, 1.732)), lambda 1.7767.
  const std::vector<std::array<double, 3>> two = {{1, 0, 0}, {2, 0.1, 0}, {3, 0.2, 0}, {4, 50, 0}};
  const auto rk = fuse(spaced(4), two, CueSet::parse("L+H"), 0.05, FusionAxis::kAgreement, FusionStats::kAll,
                       FusionScale::kRanks);
  CHECK(rk.lambda == doctest::Approx(2.0));
  CHECK(rk.coeff[0] == doctest::Approx(rk.coeff[1]));
  for (int i = 0; i < 4; ++i) CHECK(rk.VL[std::size_t(i)] == doctest::Approx(rk.VH[std::size_t(i)]));
  const auto mo = fuse(spaced(4), two, CueSet::parse("L+H"), 0.05);
  CHECK(mo.lambda == doctest::Approx(1.7767).epsilon(1e-4));
  CHECK_THROWS_AS(parse_fusion_scale("logit"), InputError);
  CHECK(parse_fusion_scale("ranks") == FusionScale::kRanks);
}

TEST_CASE("A cue without evidence at a point is left out of Eq. 10-16 and reads 0, not the lowest value") {
  // Points 0-3 apart: L = (2,0,2,0) -> VL = (1,-1,1,-1). H = (1,-1) at points
  // 0-1; at points 2-3 H has no evidence: H's mean and deviation over points
  // 0-1 are 0 and 1, VH = (1,-1,0,0); the covariance over points 0-1 only is
  // [[1,1],[1,1]]: lambda 2, coefficients (1,1)/sqrt 2, V = (VL + VH)/sqrt 2
  // + 2 sqrt 2.
  const std::vector<std::array<double, 3>> raw = {{2, 1, 0}, {0, -1, 0}, {2, NAN, 0}, {0, NAN, 0}};
  std::vector<std::array<bool, 3>> ne(4, {false, false, false});
  ne[2][kH] = ne[3][kH] = true;
  const auto r = fuse(spaced(4), raw, CueSet::parse("L+H"), 0.05, FusionAxis::kAgreement, FusionStats::kAll,
                      FusionScale::kMoments, ne);
  CHECK(r.stat_points == 2);
  CHECK(r.lambda == doctest::Approx(2.0));
  CHECK(r.coeff[0] == doctest::Approx(1 / std::sqrt(2.0)));
  CHECK(r.coeff[1] == doctest::Approx(1 / std::sqrt(2.0)));
  const double VH[] = {1, -1, 0, 0};
  for (int i = 0; i < 4; ++i) CHECK(r.VH[std::size_t(i)] == doctest::Approx(VH[i]));
  CHECK(r.V[2] == doctest::Approx(1 / std::sqrt(2.0) + 2 * std::sqrt(2.0)));
  CHECK(r.V[3] == doctest::Approx(-1 / std::sqrt(2.0) + 2 * std::sqrt(2.0)));
  // As NaN (unavailable: the lowest H, -1) instead, point 2 reads H = -1.
  const auto low = fuse(spaced(4), raw, CueSet::parse("L+H"), 0.05);
  CHECK(low.VH[2] == doctest::Approx(low.VH[1]));
  CHECK(low.VH[2] < 0);
  // Eq. 10-12 over the neighbours with evidence: a point without evidence
  // 2 cm from point 0 takes point 0's H (1, so VH = 1), point 0 keeps its own.
  std::vector<Eigen::Vector2d> xy = spaced(4);
  xy.emplace_back(0.02, 0.0);
  auto raw5 = raw;
  raw5.push_back({2, NAN, 0});
  ne.push_back({false, true, false});
  const auto n5 = fuse(xy, raw5, CueSet::parse("L+H"), 0.05, FusionAxis::kAgreement, FusionStats::kAll,
                       FusionScale::kMoments, ne);
  CHECK(n5.VH[4] == doctest::Approx(n5.VH[0]));
  CHECK(n5.VH[0] > 0);
  CHECK(n5.VH[2] == 0.0);
}
