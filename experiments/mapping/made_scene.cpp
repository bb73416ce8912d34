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

double cast_ray(const MadeScene& s, const Eigen::Vector2d& o, double angle_rad, bool with_people, int* hit_person) {
  if (hit_person) *hit_person = -1;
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
    for (std::size_t k = 0; k < s.people.size(); ++k) {
      const Disc& p = s.people[k];
      const Eigen::Vector2d oc = o - p.c;
      const double b = oc.dot(d), c = oc.squaredNorm() - p.radius_m * p.radius_m;
      const double disc = b * b - c;
      if (disc < 0) continue;
      const double t = -b - std::sqrt(disc);
      if (t > 1e-9 && t < best) {
        best = t;
        if (hit_person) *hit_person = int(k);
      }
    }
  return best;
}

LaserScan cast_scan(const MadeScene& s, const Pose2& sensor, const ScanSpec& spec, Rng* rng, bool with_people,
                    std::vector<std::int16_t>* owner) {
  if (owner) owner->assign(spec.beams, -1);
  LaserScan scan;
  scan.angle_min_rad = float(-spec.fov_rad / 2);
  scan.angle_increment_rad = float(spec.fov_rad / (spec.beams - 1));
  scan.range_min_m = 0.02f;
  scan.range_max_m = float(spec.range_max_m);
  scan.ranges_m.resize(spec.beams);
  std::normal_distribution<double> noise(0.0, spec.noise_sigma_m);
  for (int i = 0; i < spec.beams; ++i) {
    const double a = sensor.theta_rad + scan.angle_min_rad + scan.angle_increment_rad * i;
    int who = -1;
    double r = cast_ray(s, sensor.translation(), a, with_people, &who);
    if (!(r < spec.range_max_m)) {
      r = spec.range_max_m;
      who = -1;
    } else if (rng && spec.noise_sigma_m > 0) {
      r = std::max(0.03, r + noise(*rng));
      if (r >= spec.range_max_m) r = spec.range_max_m - 1e-3;
    }
    scan.ranges_m[i] = float(r);
    if (owner) (*owner)[i] = std::int16_t(who);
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

Log made_outward_log(int scans, std::uint64_t seed, double noise_sigma_m) {
  const MadeScene room = office_scene();
  Log log;
  log.info.format = "sim";
  log.info.name = "made-outward";
  log.info.source_path = "<made in code>";
  Rng rng(seed);
  ScanSpec spec;
  spec.noise_sigma_m = noise_sigma_m;
  constexpr double kDeg = M_PI / 180.0;
  Pose2 truth(-4.5, 0.0, 0.0), odo = truth;
  auto heading = [&](int k) { return 15 * kDeg * std::sin(0.2 * k); };  // a gentle wiggle along x
  for (int k = 0; k < scans; ++k) {
    if (k > 0) {
      // 0.3 m per scan pair (keyframes).
      const Pose2 step(0.3, 0.0, heading(k) - heading(k - 1));
      truth = truth * step;
      odo = odo * Pose2(step.x_m * 1.04, 0.005, step.theta_rad * 1.08 + 0.4 * kDeg);
    }
    MadeScene s = room;
    TruthFrame tf;
    tf.stamp_s = 0.2 * k;
    tf.robot_world = truth;
    // The target walks 1.2 m ahead of the robot until two thirds of the way,
    // then walks off to the side and out of view.
    Eigen::Vector2d target = truth * Eigen::Vector2d(1.2, 0.0);
    if (k > 2 * scans / 3) target = truth * Eigen::Vector2d(1.2, 0.0) + Eigen::Vector2d(0, 0.35 * (k - 2 * scans / 3));
    s.people.push_back({target, 0.2});
    // A passer-by crosses the room.
    const Eigen::Vector2d other(3.0, -3.5 + 0.15 * k);
    if (other.y() < 4.5) s.people.push_back({other, 0.2});
    PersonState ps;
    ps.id = 0;
    const Eigen::Vector2d tb = truth.inverse() * target;
    ps.x_m = tb.x();
    ps.y_m = tb.y();
    tf.target = ps;
    if (s.people.size() > 1) {
      PersonState po;
      po.id = 1;
      const Eigen::Vector2d ob = truth.inverse() * other;
      po.x_m = ob.x();
      po.y_m = ob.y();
      tf.others.push_back(po);
    }
    LaserScan scan = cast_scan(s, truth, spec, &rng, true, &tf.beam_owner);
    scan.stamp_s = tf.stamp_s;
    log.scans.push_back(scan);
    log.reference_poses.push_back(truth);
    log.scan_odometry.push_back(odo);
    OdometrySample os;
    os.stamp_s = tf.stamp_s;
    os.pose = odo;
    log.odometry.push_back(os);
    log.truth.push_back(tf);
  }
  return log;
}

MadeScene corridor_scene(double length_m, double width_m) {
  MadeScene s;
  s.walls.push_back({{-length_m / 2, -width_m / 2}, {length_m / 2, -width_m / 2}});
  s.walls.push_back({{-length_m / 2, width_m / 2}, {length_m / 2, width_m / 2}});
  return s;
}

}  // namespace tagalong::scene
