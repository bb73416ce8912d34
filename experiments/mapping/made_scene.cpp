#include "experiments/mapping/made_scene.hpp"

#include <cmath>
#include <limits>
#include <random>

namespace tagalong::scene {

void MadeScene::add_room(double x0, double y0, double x1, double y1) {
  walls.push_back({{x0, y0}, {x1, y0}});
  walls.push_back({{x1, y0}, {x1, y1}});
  walls.push_back({{x1, y1}, {x0, y1}});
  walls.push_back({{x0, y1}, {x0, y0}});
}

double cast_ray(const MadeScene& s, const Eigen::Vector2d& o, double angle_rad, bool with_people) {
  const Eigen::Vector2d d(std::cos(angle_rad), std::sin(angle_rad));
  double best = std::numeric_limits<double>::infinity();
  for (const auto& w : s.walls) {
    const Eigen::Vector2d e = w.b - w.a;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const Eigen::Vector2d ao = w.a - o;
    const double t = (ao.x() * e.y() - ao.y() * e.x()) / den;  // along the ray
    const double u = (ao.x() * d.y() - ao.y() * d.x()) / den;  // along the wall
    if (t > 1e-9 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
  }
  if (with_people)
    for (const auto& p : s.people) {
      const Eigen::Vector2d oc = o - p.c;
      const double b = oc.dot(d), c = oc.squaredNorm() - p.radius_m * p.radius_m;
      const double disc = b * b - c;
      if (disc < 0) continue;
      const double t = -b - std::sqrt(disc);
      if (t > 1e-9) best = std::min(best, t);
    }
  return best;
}

LaserScan cast_scan(const MadeScene& s, const Pose2& sensor, const ScanSpec& spec, Rng* rng, bool with_people) {
  LaserScan scan;
  scan.angle_min_rad = float(-spec.fov_rad / 2);
  scan.angle_increment_rad = float(spec.fov_rad / (spec.beams - 1));
  scan.range_min_m = 0.02f;
  scan.range_max_m = float(spec.range_max_m);
  scan.ranges_m.resize(spec.beams);
  std::normal_distribution<double> noise(0.0, spec.noise_sigma_m);
  for (int i = 0; i < spec.beams; ++i) {
    const double a = sensor.theta_rad + scan.angle_min_rad + scan.angle_increment_rad * i;
    double r = cast_ray(s, sensor.translation(), a, with_people);
    if (!(r < spec.range_max_m)) {
      r = spec.range_max_m;
    } else if (rng && spec.noise_sigma_m > 0) {
      r = std::max(0.03, r + noise(*rng));
      if (r >= spec.range_max_m) r = spec.range_max_m - 1e-3;
    }
    scan.ranges_m[i] = float(r);
  }
  scan.sanitize();
  return scan;
}

MadeScene office_scene() {
  MadeScene s;
  s.add_room(-6, -4, 8, 5);
  s.add_box(1.5, 1.0, 2.5, 1.6);
  s.add_box(-3.0, -2.5, -2.2, -1.0);
  s.add_box(4.0, -3.0, 5.5, -2.4);
  s.walls.push_back({{-1.0, 3.0}, {-1.0, 5.0}});
  s.walls.push_back({{5.0, 2.0}, {8.0, 2.0}});
  s.walls.push_back({{-6.0, 1.0}, {-4.5, 1.0}});
  return s;
}

MadeScene corridor_scene(double length_m, double width_m) {
  MadeScene s;
  s.walls.push_back({{-length_m / 2, -width_m / 2}, {length_m / 2, -width_m / 2}});
  s.walls.push_back({{-length_m / 2, width_m / 2}, {length_m / 2, width_m / 2}});
  return s;
}

}  // namespace tagalong::scene
