#include "experiments/sim/laser_sim.hpp"

#include <algorithm>
#include <cmath>

namespace tagalong::sim {

void scene_shapes(const LaserScene& scene, const std::vector<PersonPose>& people, double sensor_height_m,
                  double t_s, std::vector<Circle>& circles, std::vector<OrientedBox>& boxes) {
  circles.clear();
  boxes.clear();
  for (std::size_t i = 0; i < people.size(); ++i) {
    if (!people[i].exists) continue;
    for (const auto& leg : people[i].legs_m)
      circles.push_back({leg.x(), leg.y(), scene.leg_radius_m, std::int16_t(i)});
  }
  if (!scene.obstacles) return;
  for (const Obstacle& o : *scene.obstacles) {
    if (!o.present(t_s) || o.height_m <= sensor_height_m) continue;  // below the beam plane
    if (o.shape == Obstacle::Shape::Cylinder) circles.push_back({o.x_m, o.y_m, o.radius_m, -1});
    else boxes.push_back({o.x_m, o.y_m, o.yaw_rad, 0.5 * o.size_x_m, 0.5 * o.size_y_m, -1});
  }
}

LaserScan simulate_scan(const LaserScene& scene, const LaserSpec& spec, const Pose2& robot,
                        const std::vector<PersonPose>& people, double t_s, Rng& rng,
                        std::vector<std::int16_t>& owner) {
  thread_local std::vector<Circle> circles;
  thread_local std::vector<OrientedBox> boxes;
  scene_shapes(scene, people, spec.height_m, t_s, circles, boxes);
  const Pose2 sensor = robot * Pose2(spec.mount_x_m, 0, 0);
  ScanRays rays;
  rays.x_m = sensor.x_m;
  rays.y_m = sensor.y_m;
  rays.theta_rad = sensor.theta_rad;
  rays.beams = spec.beams;
  rays.increment_rad = spec.fov_rad / (spec.beams - 1);
  rays.angle_min_rad = -0.5 * spec.fov_rad;
  rays.max_range_m = spec.max_range_m;

  LaserScan scan;
  scan.stamp_s = t_s;
  scan.angle_min_rad = float(rays.angle_min_rad);
  scan.angle_increment_rad = float(rays.increment_rad);
  scan.range_min_m = float(spec.min_range_m);
  scan.range_max_m = float(spec.max_range_m);
  scan.mount = Pose2(spec.mount_x_m, 0, 0);
  scan.mount_height_m = spec.height_m;
  cast_scan(*scene.grid, rays, circles, boxes, scan.ranges_m, owner);

  const float rmax = float(spec.max_range_m);
  std::vector<float>& r = scan.ranges_m;
  // Mixed pixels: the beam straddles an edge and returns a range between the
  // near and the far surface (a known LMS200 artefact).
  if (spec.mixed_pixel_prob > 0) {
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const std::vector<float> clean = r;
    for (int i = 0; i + 1 < spec.beams; ++i) {
      const float a = clean[i], b = clean[i + 1];
      if (a >= rmax || b >= rmax || std::abs(a - b) < spec.mixed_edge_m) continue;
      if (U(rng) >= spec.mixed_pixel_prob) continue;
      const int k = a > b ? i : i + 1;  // the far beam picks up part of the near surface
      const double u = U(rng);
      r[k] = float(u * a + (1 - u) * b);
      owner[k] = -1;
    }
  }
  std::normal_distribution<double> N(0.0, std::max(spec.noise_sigma_m, 1e-12));
  for (int i = 0; i < spec.beams; ++i) {
    if (r[i] >= rmax) {
      r[i] = rmax;  // no return: reads as max range, marked invalid by sanitize()
      owner[i] = -1;
      continue;
    }
    if (spec.noise_sigma_m > 0) r[i] = std::min(rmax, std::max(0.0f, float(r[i] + N(rng))));
  }
  scan.sanitize();
  return scan;
}

}  // namespace tagalong::sim
