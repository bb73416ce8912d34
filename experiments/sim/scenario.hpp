#pragma once
// A simulation scenario: the world, the people and their paths, the robot,
// the sensors. Read from YAML (configs/scenarios/*.yaml); every key is checked
// and every error names the file and the dotted field.
#include <cstdint>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/pose2.hpp"
#include "experiments/sim/person_motion.hpp"
#include "experiments/sim/robot_motion.hpp"
#include "experiments/sim/world.hpp"

namespace tagalong::sim {

struct Clothes {
  Rgb shirt{40, 60, 160}, trousers{40, 40, 50}, skin{205, 160, 130}, hair{50, 35, 25};
};

// A real trajectory replayed as a pedestrian (ETH/UCY obsmat.txt rows:
// frame id x z y vx vz vy). Positions are rotated, then offset into the world;
// file time t0..t1 is played from scenario time start_s.
struct TrajectorySpec {
  std::string file;  // as given (resolved against the scenario folder, then the data folder)
  int id = -1;
  double offset_x_m = 0, offset_y_m = 0, rotation_rad = 0;
  double t0_s = 0, t1_s = 1e9, start_s = 0;
};

struct PersonSpec {
  std::string field;  // "people[2]", for errors
  bool target = false;
  double height_m = 1.7;
  double body_radius_m = 0.2;  // footprint used to check paths against walls
  Clothes clothes;
  // "procedural" (clothes colours), "inria" (a person cut out of a real INRIA
  // crop where ../shared/data/inria/pos is present; procedural otherwise, with
  // a message) or "like_target" (a look-alike: the target's own appearance).
  std::string appearance = "procedural";
  std::string inria_crop;  // file name in inria/pos; "" = drawn from the seed
  std::vector<Waypoint> waypoints;
  double start_s = 0;
  bool leave_at_end = false;
  bool replay = false;
  TrajectorySpec trajectory;
};

struct LaserSpec {
  int beams = 361;            // SICK LMS200: 180 deg at 0.5 deg
  double fov_rad = M_PI;
  double max_range_m = 8.0;   // LMS200 8 m mode (8.191 m in the DP-SLAM log)
  double min_range_m = 0.05;
  double noise_sigma_m = 0.01;  // our choice; the datasheet gives +-15 mm systematic
  double mixed_pixel_prob = 0.0;  // chance that a beam at a depth edge returns a mix
  double mixed_edge_m = 0.3;      // range jump that counts as an edge
  double mount_x_m = 0.1, height_m = 0.3;  // 300 mm above the floor (paper)
};

struct CameraSpec {
  bool enabled = true;
  int width_px = 640, height_px = 480;
  double hfov_rad = 70.0 * M_PI / 180.0;  // paper: about 70 deg
  double x_m = 0.05, y_m = 0.0, z_m = 0.8, yaw_rad = 0.0;  // 800 mm above the floor (paper)
  // Tilt (pitch down positive, roll about the optical axis): the paper gives
  // none; level by default.
  double pitch_rad = 0.0, roll_rad = 0.0;
  double rate_hz = 10.0;
  int jpeg_quality = 85;
  double lighting_variation = 0.25;  // share of brightness that varies along the corridor
};

struct Scenario {
  std::string file, name, family = "custom";
  std::uint64_t seed = 1;
  double duration_s = 30.0, rate_hz = 10.0;
  // World: a generated corridor, or a map file io/ reads.
  bool use_map = false;
  std::string map_file;
  CorridorSpec corridor;
  std::vector<Obstacle> obstacles;
  std::string wall_material = "concrete";
  double wall_height_m = 2.5;
  std::vector<PersonSpec> people;  // the target first
  Pose2 robot_start{0.5, 0.0, 0.0};
  RobotOptions robot;
  OdometryNoise odometry;
  bool avoid_collisions = true;  // walkers dodge each other, the robot, walls, obstacles (crowd.hpp)
  bool return_home = false;
  std::string return_planner = "laplace";  // or "trail": pure pursuit on the outward trail
  double return_wait_s = 1.0;  // after the target stops
  LaserSpec laser;
  CameraSpec camera;
  GaitOptions gait;
};

Scenario load_scenario(const std::string& file);
Scenario parse_scenario(const ConfigReader& cfg);

}  // namespace tagalong::sim
