#include "laser/leg_templates.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace tagalong::laser {

namespace {
// Range (m) along a ray at angle phi from the template's centre ray to the
// front surface of the template's legs, relative to U; T_max where it misses.
double template_depth_m(const LegTemplate& t, double U, double phi, double radius, double tmax_m) {
  const double dx = std::cos(phi), dy = std::sin(phi);
  double best = tmax_m;
  for (const auto& leg : t.legs) {
    // Leg centre: front surface at U + depth, so the centre is one radius behind.
    const double cx = U + leg.depth_m + radius, cy = leg.lateral_m;
    const double b = dx * cx + dy * cy;
    const double c = cx * cx + cy * cy - radius * radius;
    const double disc = b * b - c;
    if (disc < 0) continue;
    const double hit = b - std::sqrt(disc);
    if (hit > 0) best = std::min(best, hit - U);
  }
  return std::clamp(best, -tmax_m, tmax_m);
}
}  // namespace

LegTemplateMatcher::LegTemplateMatcher(const LaserOptions& opt, double angle_increment_rad, double max_range_m)
    : opt_(opt), inc_(std::abs(angle_increment_rad)) {
  if (!(inc_ > 0) || !std::isfinite(inc_)) throw InputError("", "scan.angle_increment", "must be a positive number");
  if (!(max_range_m > 0) || !std::isfinite(max_range_m)) max_range_m = 30.0;
  const std::size_t bins = std::size_t(std::ceil(max_range_m / opt_.sample_bin_m)) + 1;
  A_.resize(bins);
  T_.resize(bins);
  const double tmax_m = opt_.t_max_mm / 1000.0;
  for (std::size_t b = 0; b < bins; ++b) {
    const double U = std::max((double(b) + 0.5) * opt_.sample_bin_m, 0.05);
    // Eq. 7; capped at 400 beams so that a point at the sensor cannot blow up.
    const int A = std::min(400, int(std::lround(std::atan(opt_.leg_gap_m / (2.0 * U)) / inc_)));
    A_[b] = A;
    T_[b].resize(opt_.templates.size());
    for (std::size_t t = 0; t < opt_.templates.size(); ++t) {
      auto& v = T_[b][t];
      v.resize(std::size_t(2 * A + 1));
      for (int k = -A; k <= A; ++k)
        v[std::size_t(k + A)] =
            float(1000.0 * template_depth_m(opt_.templates[t], U, k * inc_, opt_.leg_radius_m, tmax_m));
    }
  }
}

std::size_t LegTemplateMatcher::bin(double range_m) const {
  const double b = std::floor(std::max(range_m, 0.0) / opt_.sample_bin_m);
  return std::min(std::size_t(b), A_.size() - 1);
}

const std::vector<float>& LegTemplateMatcher::sampled(std::size_t t, double range_m) const {
  return T_.at(bin(range_m)).at(t);
}

int LegTemplateMatcher::half_width_beams(double range_m) const { return A_[bin(range_m)]; }

LegScore LegTemplateMatcher::score(const LaserScan& scan, const RepresentativePoint& p) const {
  const std::size_t b = bin(p.range_m);
  const int A = A_[b];
  const double tmax = opt_.t_max_mm;
  const long n = long(scan.size());
  // Observed profile D(theta+k) - U in mm, clipped to [0, T_max]. Eq. 5's
  // T_max is the largest value the difference takes, and Eq. 5 subtracts S
  // from 2A T_max, the worst case of a sum of 2A terms each at most T_max: with
  // U the nearest range of the window (Eq. 1) no difference is negative. A
  // beam nearer than U (an object in front of, or beside, a leg that Eq. 1 did
  // not fill over) reads as 0, so it costs at most T_max like any other beam,
  // not up to 2 T_max as a clip at -T_max allowed. On the real labelled legs
  // (tagalong legs-eval, point AUC of L at leg points vs elsewhere) this
  // raised 0.486 to 0.591: beside real legs there is often clutter nearer than
  // the leg, which the old clip punished twice.
  thread_local std::vector<float> obs;
  obs.resize(std::size_t(2 * A + 1));
  // Beam order follows the angle; a negative increment flips the profile.
  const int dir = scan.angle_increment_rad >= 0 ? 1 : -1;
  for (int k = -A; k <= A; ++k) {
    const long j = long(p.beam) + dir * k;
    double d = tmax;
    if (j >= 0 && j < n && scan.is_valid(std::size_t(j)))
      d = std::clamp(1000.0 * (double(scan.ranges_m[std::size_t(j)]) - p.range_m), 0.0, tmax);
    obs[std::size_t(k + A)] = float(d);
  }
  const float tmax_f = float(tmax);
  const double bg = opt_.background_mm > 0 ? opt_.background_mm : tmax;
  LegScore s;
  s.A = A;
  s.S = 1e300;
  for (std::size_t t = 0; t < T_[b].size(); ++t) {
    const auto& T = T_[b][t];
    double sum = 0;
    // Background beams (no leg in the template: T_max) apart from leg
    // beams: behind the legs anything from background_mm on is empty (the
    // template draws no leg within 0.5 mm of T_max).
    for (std::size_t k = 0; k < T.size(); ++k)
      sum += T[k] >= tmax_f - 0.5f ? std::max(0.0, bg - double(obs[k])) : std::abs(double(obs[k]) - double(T[k]));
    if (sum < s.S) {
      s.S = sum;
      s.best_template = int(t);
    }
  }
  s.L = 2.0 * A * tmax - s.S;
  if (opt_.per_beam_score) s.L /= double(2 * A + 1);
  return s;
}

std::vector<LegScore> LegTemplateMatcher::score_all(const LaserScan& scan,
                                                     const std::vector<RepresentativePoint>& pts) const {
  std::vector<LegScore> out;
  out.reserve(pts.size());
  for (const auto& p : pts) out.push_back(score(scan, p));
  return out;
}

}  // namespace tagalong::laser
