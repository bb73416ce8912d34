#pragma once
// Small scenes made in code, with exact ground truth, for the mapping tests,
// benchmarks and the demo when no log is at hand: walls as segments, people
// as circles, scans ray-cast from a pose with optional range noise.
#include <cstdint>
#include <vector>
#include <Eigen/Core>

#include "core/laser_scan.hpp"
#include "core/log.hpp"
#include "core/pose2.hpp"
#include "core/rng.hpp"

namespace tagalong::scene {

struct Segment {
  Eigen::Vector2d a, b;
};
struct Disc {
  Eigen::Vector2d c;
  double radius_m = 0.2;
};

struct MadeScene {
  std::vector<Segment> walls;
  std::vector<Disc> people;
  // A closed rectangular room [x0,x1] x [y0,y1].
  void add_room(double x0, double y0, double x1, double y1);
  void add_box(double x0, double y0, double x1, double y1) { add_room(x0, y0, x1, y1); }
};

struct ScanSpec {
  int beams = 361;
  double fov_rad = M_PI;          // centred on the sensor's x axis
  double range_max_m = 8.0;       // beyond: no return, stored as range_max
  double noise_sigma_m = 0.0;
};

// Distance along the ray from `origin` in direction `angle` to the first wall
// or person, or +inf; `hit_person` gets the index of the person hit or -1.
double cast_ray(const MadeScene& s, const Eigen::Vector2d& origin, double angle_rad, bool with_people = true,
                int* hit_person = nullptr);
// A scan from the sensor at world pose `sensor` (mount left at identity);
// `owner` (if given) gets per beam -1 for the static world or no return, else
// the index of the person hit.
LaserScan cast_scan(const MadeScene& s, const Pose2& sensor, const ScanSpec& spec, Rng* rng = nullptr,
                    bool with_people = true, std::vector<std::int16_t>* owner = nullptr);
// An office-like test scene: a room with inner boxes and an L-shaped wall,
// features in every direction so that ICP is well constrained.
MadeScene office_scene();
// An outward way through the office scene: the robot follows a person who
// walks ahead of it and then walks off; a second person crosses its path.
// Odometry drifts (distance and heading gains); reference poses and truth
// (poses, people, beam owners) are exact.
Log made_outward_log(int scans, std::uint64_t seed, double noise_sigma_m = 0.01);

// Two parallel walls `width_m` apart along x, `length_m` long (no end walls).
MadeScene corridor_scene(double length_m, double width_m);

}  // namespace tagalong::scene
