#pragma once
// A small scene maker for the tracker's tests and benchmarks: people as pairs
// of walking legs (circles) and a coloured box on the image, a static robot, a
// corridor of two walls. Not the simulator (experiments/sim): it exists so
// that the tracker can be tested on scenes with exact truth without it.
#include <cstdint>
#include <vector>
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/log.hpp"

namespace tagalong::synth {

struct Person {
  int id = 0;                      // 0 = the target
  Eigen::Vector2d start_m{2, 0};   // robot base frame
  Eigen::Vector2d vel_mps{0, 0};
  cv::Scalar shirt_bgr{40, 40, 200}, trousers_bgr{60, 40, 30};
  double height_m = 1.7, width_m = 0.45;
};

struct SceneOptions {
  int scans = 50;
  double dt_s = 0.1;
  int beams = 361;
  double fov_rad = M_PI;
  double range_max_m = 8.0;
  double corridor_half_width_m = 1.5;  // walls at y = +-this (0: none)
  double range_noise_m = 0.005;
  bool images = true;
  int image_w = 640, image_h = 480;
  std::uint64_t seed = 1;
  std::vector<Person> people;
};

Eigen::Vector2d position_at(const Person& p, double t_s);
// One scan of the people (two legs each, gait phase from time) and walls.
LaserScan render_scan(const SceneOptions& o, double t_s, std::vector<std::int16_t>* owner, std::uint64_t seed);
cv::Mat render_image(const SceneOptions& o, const CameraModel& cam, double t_s, std::uint64_t seed);
// A whole log with truth (target id 0) and PNG-encoded images.
Log make_log(const SceneOptions& o);

}  // namespace tagalong::synth
