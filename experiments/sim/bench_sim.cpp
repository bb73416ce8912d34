#include "experiments/sim/bench_sim.hpp"

#include <chrono>
#include <ctime>
#include <opencv2/imgcodecs.hpp>
#include <cmath>

#include "experiments/sim/camera_render.hpp"
#include "experiments/sim/laser_sim.hpp"
#include "experiments/sim/simulator.hpp"

namespace tagalong::sim {

Scenario bench_scenario(double duration_s) {
  Scenario s;
  s.file = "<bench>";
  s.name = s.family = "bench";
  s.duration_s = duration_s;
  s.corridor.length_m = 30;
  s.corridor.width_m = 2.0;
  auto person = [](bool target, std::vector<Waypoint> w, double start, Rgb shirt) {
    PersonSpec p;
    p.field = "bench";
    p.target = target;
    p.waypoints = std::move(w);
    p.start_s = start;
    p.clothes.shirt = shirt;
    return p;
  };
  s.people.push_back(person(true, {{2, 0, 1, 0}, {25, 0, 0.38, 0}}, 0, {190, 40, 40}));
  s.people.push_back(person(false, {{29, -0.6, 1, 0}, {0.6, -0.6, 0.9, 0}}, 0, {40, 160, 60}));
  s.people.push_back(person(false, {{29, 0.6, 1, 0}, {0.6, 0.6, 0.8, 0}}, 10, {40, 60, 170}));
  s.people.push_back(person(false, {{8, 0.5, 1, 0}, {28, 0.5, 0.6, 0}}, 0, {200, 200, 60}));
  s.people.push_back(person(false, {{14, -0.5, 1, 3}, {28, -0.5, 0.5, 0}}, 0, {120, 40, 120}));
  return s;
}

namespace {

// Baseline: march in quarter-cell steps, test every circle on every beam.
void naive_scan(const OccupancyGrid& g, const ScanRays& r, const std::vector<Circle>& circles,
                std::vector<float>& ranges) {
  ranges.resize(r.beams);
  const double step = 0.25 * g.resolution_m;
  for (int i = 0; i < r.beams; ++i) {
    const double a = r.theta_rad + r.angle_min_rad + r.increment_rad * i;
    const double dx = std::cos(a), dy = std::sin(a);
    double t = 0;
    for (; t < r.max_range_m; t += step) {
      const Eigen::Vector2i c = g.cell_of({r.x_m + t * dx, r.y_m + t * dy});
      if (!g.in_bounds(c.x(), c.y())) {
        t = r.max_range_m;
        break;
      }
      if (g.at(c.x(), c.y()) != Cell::Free) break;
    }
    double best = std::min(t, r.max_range_m);
    for (const Circle& c : circles) {
      const double tc = ray_circle(r.x_m, r.y_m, dx, dy, c);
      if (tc > 0 && tc < best) best = tc;
    }
    ranges[i] = float(best);
  }
}

// CPU time of this process: the machine is shared, so wall time would count
// other people's jobs; with one thread this is the time on one core.
double now_s() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace

RaycastBench bench_raycast(double seconds) {
  const Scenario s = bench_scenario();
  const SimWorld w = build_sim_world(s, {});
  const GridRayCaster caster(w.world.grid);
  LaserScene scene{&caster, &w.world.obstacles, 0.06};
  // Poses along the run: the robot 1.5 m behind the target, people where they are.
  struct Frame {
    ScanRays rays;
    std::vector<Circle> circles;
  };
  std::vector<Frame> frames;
  for (double t = 0; t < 60; t += 0.5) {
    std::vector<PersonPose> poses;
    for (const auto& m : w.people) poses.push_back(m.at(t));
    Frame f;
    f.rays.x_m = std::max(0.5, poses[0].pos_m.x() - 1.5);
    f.rays.y_m = 0.0;
    std::vector<OrientedBox> boxes;
    scene_shapes(scene, poses, 0.3, t, f.circles, boxes);
    frames.push_back(f);
  }
  RaycastBench out;
  std::vector<float> a, b;
  std::vector<std::int16_t> owner;
  for (const Frame& f : frames) {
    cast_scan(caster, f.rays, f.circles, {}, a, owner);
    naive_scan(w.world.grid, f.rays, f.circles, b);
    for (int i = 0; i < f.rays.beams; ++i) out.max_abs_diff_m = std::max(out.max_abs_diff_m, double(std::abs(a[i] - b[i])));
  }
  auto rate = [&](auto&& fn) {
    std::size_t n = 0;
    const double t0 = now_s();
    double t1 = t0;
    while (t1 - t0 < seconds) {
      for (const Frame& f : frames) fn(f);
      n += frames.size();
      t1 = now_s();
    }
    return double(n) / (t1 - t0);
  };
  out.scans_per_s = rate([&](const Frame& f) { cast_scan(caster, f.rays, f.circles, {}, a, owner); });
  out.naive_scans_per_s = rate([&](const Frame& f) { naive_scan(w.world.grid, f.rays, f.circles, b); });
  return out;
}

LogBench bench_log(double duration_s) {
  Scenario s = bench_scenario(duration_s);
  LogBench out;
  double t0 = now_s();
  const Log log = simulate(s, 1);
  out.seconds = now_s() - t0;
  out.scans = log.scans.size();
  out.frames = log.frames.size();
  for (const auto& f : log.frames) out.jpeg_bytes += f.data.size();
  // Where the camera time goes: rendering vs JPEG encoding.
  {
    const SimWorld w = build_sim_world(s, {});
    const GridRayCaster caster(w.world.grid);
    CameraRenderer r(w.world, caster, camera_model(s.camera), s.camera.lighting_variation, 1);
    std::vector<FigureStyle> styles;
    for (const auto& p : w.specs) styles.push_back({p.clothes, p.height_m, {}});
    std::vector<PersonPose> poses;
    cv::Mat img;
    const int n = 30;
    double render = 0, encode = 0, boxes = 0;
    for (int k = 0; k < n; ++k) {
      const double t = k * duration_s / n;
      poses.clear();
      for (const auto& m : w.people) poses.push_back(m.at(t));
      const Pose2 robot(std::max(0.5, poses[0].pos_m.x() - 1.5), 0, 0);
      double a = now_s();
      const auto figs = r.figures(robot, poses, styles, t);
      std::vector<PersonState> st(poses.size());
      std::vector<PersonState*> ptr;
      for (auto& x : st) ptr.push_back(&x);
      r.boxes(robot, figs, poses.size(), ptr);
      double b = now_s();
      r.render_into(robot, figs, img);
      double c = now_s();
      encode_frame(img, t, s.camera.jpeg_quality);
      double d = now_s();
      boxes += b - a;
      render += c - b;
      encode += d - c;
    }
    out.boxes_ms = 1e3 * boxes / n;
    out.render_ms = 1e3 * render / n;
    out.encode_ms = 1e3 * encode / n;
  }
  s.camera.enabled = false;
  t0 = now_s();
  simulate(s, 1);
  out.laser_only_seconds = now_s() - t0;
  return out;
}

}  // namespace tagalong::sim
