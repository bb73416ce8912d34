#include <cmath>

#include <doctest/doctest.h>

#include "core/config.hpp"
#include "laser/leg_templates.hpp"
#include "laser/representative_points.hpp"
#include "test_support.hpp"

using namespace tagalong;
using namespace tagalong::laser;

namespace {
constexpr double kInc = 0.5 * M_PI / 180.0;

LaserScan flat_scan(int beams, float range) {
  LaserScan s;
  s.angle_min_rad = float(-(beams / 2) * kInc);
  s.angle_increment_rad = float(kInc);
  s.range_min_m = 0.05f;
  s.range_max_m = 10.0f;
  s.ranges_m.assign(std::size_t(beams), range);
  s.sanitize();
  return s;
}
}  // namespace

TEST_CASE("Eq. 1-2: beams between two legs get the legs' range, all others keep theirs") {
  // Background at 3 m; left... two legs at 2 m on beams 15-17 and 23-25, the
  // gap 18-22 sees the background, beam 20 has no return at all.
  LaserScan s = flat_scan(41, 3.0f);
  for (int b : {15, 16, 17, 23, 24, 25}) s.ranges_m[std::size_t(b)] = 2.0f;
  s.ranges_m[20] = NAN;
  s.sanitize();
  LaserOptions opt;  // W = 0.5 m: the window at 2 m is atan(0.25 / 2) / 0.5 deg = 14 beams
  const auto pts = representative_points(s, opt);
  REQUIRE(pts.size() == 41);  // the invalid beam 20 is filled, so it has a point
  for (const auto& p : pts) {
    CAPTURE(p.beam);
    const bool gap = p.beam >= 18 && p.beam <= 22;
    CHECK(p.filled == gap);
    const double expect = gap ? 2.0 : double(s.ranges_m[p.beam]);
    CHECK(p.range_m == doctest::Approx(expect));
    CHECK(p.xy_m.x() == doctest::Approx(expect * std::cos(s.angle_rad(p.beam))));
    CHECK(p.xy_m.y() == doctest::Approx(expect * std::sin(s.angle_rad(p.beam))));
  }
  // A gap wider than W is not bridged: legs 60 cm apart (35 beams at 2 m).
  LaserScan wide = flat_scan(81, 3.0f);
  for (int b : {20, 21, 22, 56, 57, 58}) wide.ranges_m[std::size_t(b)] = 2.0f;
  wide.sanitize();
  for (const auto& p : representative_points(wide, opt)) CHECK_FALSE(p.filled);
}

TEST_CASE("Each leg template is the best match for a leg pair drawn in its own stance") {
  LaserOptions opt;
  opt.per_beam_score = false;  // Eq. 5 as printed
  REQUIRE(opt.templates.size() == 7);
  const double U = 2.0;
  const int beams = 181;
  const LegTemplateMatcher m(opt, kInc, 10.0);
  const int A = int(std::lround(std::atan(opt.leg_gap_m / (2 * U)) / kInc));
  CHECK(m.half_width_beams(U) == A);
  for (std::size_t t = 0; t < opt.templates.size(); ++t) {
    CAPTURE(opt.templates[t].name);
    // Scan of this template's legs, front of the nearest leg at U on the
    // centre beam, background at 5 m (beyond T_max).
    LaserScan s = flat_scan(beams, 5.0f);
    for (int i = 0; i < beams; ++i) {
      const double a = s.angle_rad(std::size_t(i));
      for (const auto& leg : opt.templates[t].legs) {
        const double cx = U + leg.depth_m + opt.leg_radius_m, cy = leg.lateral_m;
        const double b = std::cos(a) * cx + std::sin(a) * cy;
        const double disc = b * b - (cx * cx + cy * cy - opt.leg_radius_m * opt.leg_radius_m);
        if (disc >= 0) s.ranges_m[std::size_t(i)] = std::min(s.ranges_m[std::size_t(i)], float(b - std::sqrt(disc)));
      }
    }
    s.sanitize();
    RepresentativePoint p;
    p.beam = beams / 2;
    p.range_m = U;
    const LegScore sc = m.score(s, p);
    CHECK(sc.best_template == int(t));
    CHECK(sc.A == A);
    CHECK(sc.L == doctest::Approx(2.0 * A * opt.t_max_mm - sc.S));
    // The matching template explains the profile to within sampling error
    // (10 mm bins, cm-scale per beam), far better than an empty view, whose
    // sum is T_max on every beam where a leg is.
    CHECK(sc.S < 0.15 * (2 * A + 1) * opt.t_max_mm);
    for (std::size_t o = 0; o < opt.templates.size(); ++o) {
      if (o == t) continue;
      double other = 0;
      const auto& T = m.sampled(o, U);
      for (int k = -A; k <= A; ++k) {
        const double d = std::clamp(1000.0 * (s.ranges_m[std::size_t(beams / 2 + k)] - U), 0.0, 700.0);
        other += std::abs(d - T[std::size_t(k + A)]);
      }
      CHECK(other > sc.S);
    }
  }
  // A flat wall at U scores far below any leg stance (L small), a clean open
  // stance near 2 A T_max.
  LaserScan wall = flat_scan(beams, float(U));
  RepresentativePoint p;
  p.beam = beams / 2;
  p.range_m = U;
  CHECK(m.score(wall, p).L < 0.5 * 2 * A * opt.t_max_mm);
  // per_beam_score divides Eq. 5 by the window's 2A + 1 beams.
  LaserOptions per = opt;
  per.per_beam_score = true;
  const LegTemplateMatcher mp(per, kInc, 10.0);
  CHECK(mp.score(wall, p).L == doctest::Approx(m.score(wall, p).L / (2 * A + 1)));
  CHECK(mp.score(wall, p).S == doctest::Approx(m.score(wall, p).S));
}

namespace {
// One template (a single leg) at U = 2 m; a 181-beam scan showing exactly
// that leg at the centre beam, every other beam at `background_m`.
struct OneLeg {
  static constexpr double kU = 2.0;
  LaserOptions opt = [] {
    LaserOptions o;
    o.per_beam_score = false;
    o.templates = {{"one", {{0.0, 0.0}}}};
    return o;
  }();
  LegTemplateMatcher m{opt, kInc, 10.0};
  int c = 181 / 2;
  int A = m.half_width_beams(kU);
  std::vector<float> T = m.sampled(0, kU);
  LaserScan scan;
  RepresentativePoint p;
  explicit OneLeg(float background_m) : scan(flat_scan(181, background_m)) {
    for (int k = -A; k <= A; ++k)
      if (T[std::size_t(k + A)] < opt.t_max_mm) scan.ranges_m[std::size_t(c + k)] = float(kU + T[std::size_t(k + A)] / 1000.0);
    scan.sanitize();
    p.beam = std::size_t(c);
    p.range_m = kU;
  }
};
}  // namespace

TEST_CASE("Eq. 5-6: a beam nearer than U costs T_max, no more, like an empty beam") {
  // One template (a single leg), background at 5 m (beyond T_max). The
  // window's beams off the leg match the template's T_max exactly; putting an
  // object 1 m nearer than U on n of them adds exactly n T_max to S: their
  // difference D - U = -1000 mm reads as 0 (clipped to [0, T_max]), the
  // template says T_max there. A clip at -T_max would have added 2 n T_max.
  const OneLeg t(5.0f);
  const LaserOptions& opt = t.opt;
  const LegTemplateMatcher& m = t.m;
  const int A = t.A, c = t.c;
  const auto& T = t.T;
  LaserScan s = t.scan;
  const RepresentativePoint& p = t.p;
  const LegScore clean = m.score(s, p);
  CHECK(clean.S < 0.5);  // float rounding of the drawn ranges only
  CHECK(clean.L == doctest::Approx(2.0 * A * opt.t_max_mm - clean.S));
  // The outermost 4 beams on one side carry the nearer object.
  REQUIRE(T[0] == doctest::Approx(opt.t_max_mm));
  for (int k = 0; k < 4; ++k) s.ranges_m[std::size_t(c - A + k)] = float(OneLeg::kU - 1.0);
  s.sanitize();
  const LegScore near = m.score(s, p);
  CHECK(near.S - clean.S == doctest::Approx(4 * opt.t_max_mm));
  CHECK(near.L == doctest::Approx(clean.L - 4 * opt.t_max_mm));
}

TEST_CASE("Background beams: a return behind the legs costs background_mm minus its depth, none from there on") {
  // One single-leg template at U = 2 m; the window's beams off the leg see a
  // wall 0.35 m behind U (D - U = 350 mm). As printed (background = T_max =
  // 700) each such beam costs 700 - 350 = 350 mm; with background_mm 300 it
  // is empty (0); with 500, 150 mm.
  const OneLeg t(float(OneLeg::kU + 0.35));
  LaserOptions opt = t.opt;
  const RepresentativePoint& p = t.p;
  const LaserScan& s = t.scan;
  int off_leg = 0;
  for (float v : t.T) off_leg += v >= opt.t_max_mm - 0.5 ? 1 : 0;
  REQUIRE(off_leg > 0);
  const double printed = t.m.score(s, p).S;
  CHECK(printed == doctest::Approx(350.0 * off_leg).epsilon(1e-3));
  opt.background_mm = 300;
  CHECK(LegTemplateMatcher(opt, kInc, 10.0).score(s, p).S < 0.5 * off_leg);  // float rounding only
  opt.background_mm = 500;
  CHECK(LegTemplateMatcher(opt, kInc, 10.0).score(s, p).S == doctest::Approx(150.0 * off_leg).epsilon(1e-3));
  opt.background_mm = 800;  // above T_max
  CHECK_THROWS_AS(opt.validate("x.yaml"), InputError);
}

TEST_CASE("Laser options read from YAML and reject bad values") {
  YAML::Node n = YAML::Load("{leg_gap_m: 0.4, t_max_mm: 500, templates: [{name: one, legs: [[0, 0]]}]}");
  const auto o = LaserOptions::from_yaml(ConfigReader(n, "x.yaml", "laser"));
  CHECK(o.leg_gap_m == 0.4);
  CHECK(o.t_max_mm == 500);
  REQUIRE(o.templates.size() == 1);
  CHECK_THROWS_AS(LaserOptions::from_yaml(ConfigReader(YAML::Load("{leg_gap_m: -1}"), "x.yaml", "laser")), InputError);
  CHECK_THROWS_AS(LaserOptions::from_yaml(ConfigReader(YAML::Load("{bogus: 1}"), "x.yaml", "laser")), InputError);
  // paper.yaml's section equals the defaults.
  const auto paper = ConfigReader::load(std::string(TAGALONG_SOURCE_DIR) + "/configs/paper.yaml");
  const auto p = LaserOptions::from_yaml(paper.child("laser"));
  const LaserOptions d;
  CHECK(p.leg_gap_m == d.leg_gap_m);
  CHECK(p.t_max_mm == d.t_max_mm);
  CHECK(p.background_mm == d.background_mm);
  REQUIRE(p.templates.size() == d.templates.size());
  for (std::size_t i = 0; i < d.templates.size(); ++i) {
    CHECK(p.templates[i].name == d.templates[i].name);
    REQUIRE(p.templates[i].legs.size() == d.templates[i].legs.size());
    for (std::size_t k = 0; k < d.templates[i].legs.size(); ++k) {
      CHECK(p.templates[i].legs[k].lateral_m == d.templates[i].legs[k].lateral_m);
      CHECK(p.templates[i].legs[k].depth_m == d.templates[i].legs[k].depth_m);
    }
  }
}
