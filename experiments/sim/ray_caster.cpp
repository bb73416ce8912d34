#include "experiments/sim/ray_caster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tagalong::sim {

double ray_circle(double ox, double oy, double dx, double dy, const Circle& c) {
  const double px = c.x_m - ox, py = c.y_m - oy;
  const double b = px * dx + py * dy;
  const double cc = px * px + py * py - c.r_m * c.r_m;
  if (cc <= 0) return -1;  // origin inside
  const double disc = b * b - cc;
  if (disc < 0 || b <= 0) return -1;
  return b - std::sqrt(disc);
}

double ray_box(double ox, double oy, double dx, double dy, const OrientedBox& bx) {
  const double c = std::cos(bx.yaw_rad), s = std::sin(bx.yaw_rad);
  const double px = ox - bx.x_m, py = oy - bx.y_m;
  const double lx = c * px + s * py, ly = -s * px + c * py;
  const double ldx = c * dx + s * dy, ldy = -s * dx + c * dy;
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  const double o[2] = {lx, ly}, d[2] = {ldx, ldy}, h[2] = {bx.half_x_m, bx.half_y_m};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(o[k]) > h[k]) return -1;
      continue;
    }
    double a = (-h[k] - o[k]) / d[k], b = (h[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1 || t0 <= 0) return -1;
  return t0;
}

namespace {
// Beam index range [lo, hi] whose angles fall within [a0, a1] (sensor frame).
inline void beam_span(const ScanRays& r, double a0, double a1, int& lo, int& hi) {
  lo = std::max(0, int(std::ceil((a0 - r.angle_min_rad) / r.increment_rad)));
  hi = std::min(r.beams - 1, int(std::floor((a1 - r.angle_min_rad) / r.increment_rad)));
}
}  // namespace

void cast_scan(const GridRayCaster& grid, const ScanRays& r, const std::vector<Circle>& circles,
               const std::vector<OrientedBox>& boxes, std::vector<float>& ranges_m,
               std::vector<std::int16_t>& owner) {
  ranges_m.resize(r.beams);
  owner.assign(r.beams, -1);
  // Beam directions by rotation recurrence would drift; sin/cos per beam is
  // cheap beside the traversal.
  thread_local std::vector<double> dir;
  dir.resize(2 * std::size_t(r.beams));
  for (int i = 0; i < r.beams; ++i) {
    const double a = r.theta_rad + r.angle_min_rad + r.increment_rad * i;
    dir[2 * i] = std::cos(a);
    dir[2 * i + 1] = std::sin(a);
    ranges_m[i] = float(grid.cast(r.x_m, r.y_m, dir[2 * i], dir[2 * i + 1], r.max_range_m).t_m);
  }
  for (const Circle& c : circles) {
    const double dx = c.x_m - r.x_m, dy = c.y_m - r.y_m;
    const double d = std::hypot(dx, dy);
    if (d <= c.r_m || d - c.r_m >= r.max_range_m) continue;
    const double bearing = wrap_angle(std::atan2(dy, dx) - r.theta_rad);
    const double half = std::asin(c.r_m / d);
    int lo, hi;
    beam_span(r, bearing - half, bearing + half, lo, hi);
    for (int i = lo; i <= hi; ++i) {
      const double t = ray_circle(r.x_m, r.y_m, dir[2 * i], dir[2 * i + 1], c);
      if (t > 0 && t < ranges_m[i]) {
        ranges_m[i] = float(t);
        owner[i] = c.owner;
      }
    }
  }
  for (const OrientedBox& b : boxes) {
    const double cx = std::cos(b.yaw_rad), sx = std::sin(b.yaw_rad);
    double amin = 1e9, amax = -1e9;
    for (int k = 0; k < 4; ++k) {
      const double ux = (k & 1 ? 1 : -1) * b.half_x_m, uy = (k & 2 ? 1 : -1) * b.half_y_m;
      const double px = b.x_m + cx * ux - sx * uy - r.x_m, py = b.y_m + sx * ux + cx * uy - r.y_m;
      const double a = wrap_angle(std::atan2(py, px) - r.theta_rad);
      amin = std::min(amin, a);
      amax = std::max(amax, a);
    }
    if (amax - amin > M_PI) {  // straddles the back of the sensor: test every beam
      amin = -M_PI;
      amax = M_PI;
    }
    int lo, hi;
    beam_span(r, amin, amax, lo, hi);
    for (int i = lo; i <= hi; ++i) {
      const double t = ray_box(r.x_m, r.y_m, dir[2 * i], dir[2 * i + 1], b);
      if (t > 0 && t < ranges_m[i]) {
        ranges_m[i] = float(t);
        owner[i] = b.owner;
      }
    }
  }
}

}  // namespace tagalong::sim
