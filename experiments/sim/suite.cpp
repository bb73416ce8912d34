#include "experiments/sim/suite.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <omp.h>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/rng.hpp"
#include "experiments/sim/simulator.hpp"
#include "io/log_hdf5.hpp"

namespace tagalong::sim {
namespace fs = std::filesystem;

namespace {
Range read_range(const ConfigReader& c, const std::string& key, Range r) {
  if (!c.has(key)) return r;
  std::vector<double> v;
  c.get(key, v);
  if (v.size() != 2 || !(v[0] <= v[1]) || !std::isfinite(v[0]) || !std::isfinite(v[1]))
    c.fail(key, "a range is [low, high] with low <= high");
  return {v[0], v[1]};
}

double draw(Rng& rng, Range r) { return r.lo + (r.hi - r.lo) * std::uniform_real_distribution<double>(0, 1)(rng); }

bool same(const Rgb& a, const Rgb& b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

Rgb random_colour(Rng& rng, bool saturated) {
  // HSV draw: clothing colours are saturated for shirts, darker for trousers.
  std::uniform_real_distribution<double> U(0, 1);
  const double h = 360 * U(rng), sat = saturated ? 0.5 + 0.5 * U(rng) : 0.2 * U(rng),
               val = saturated ? 0.45 + 0.5 * U(rng) : 0.15 + 0.45 * U(rng);
  const double c = val * sat, x = c * (1 - std::abs(std::fmod(h / 60, 2) - 1)), m = val - c;
  double r = 0, g = 0, b = 0;
  switch (int(h / 60) % 6) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x;
  }
  auto q = [&](double v) { return std::uint8_t(std::lround(255 * std::clamp(v + m, 0.0, 1.0))); };
  return {q(r), q(g), q(b)};
}
bool segment_clear(const Waypoint& a, const Waypoint& b, const std::vector<Obstacle>& obs, double margin_m,
                   const Obstacle** hit = nullptr) {
  for (double u = 0; u <= 1.0; u += 0.01)
    for (const auto& o : obs)
      if (o.signed_distance(a.x_m + u * (b.x_m - a.x_m), a.y_m + u * (b.y_m - a.y_m)) < margin_m) {
        if (hit) *hit = &o;
        return false;
      }
  return true;
}

bool clear_of(const std::vector<Waypoint>& w, const std::vector<Obstacle>& obs, double margin_m) {
  for (std::size_t i = 1; i < w.size(); ++i)
    if (!segment_clear(w[i - 1], w[i], obs, margin_m)) return false;
  return true;
}

// A walker along the corridor steers around each obstacle on its line: one
// waypoint beside it, on the side with more room (within +-half_width_m of the
// axis), a body's clearance away. Walkers also dodge at run time (crowd.hpp);
// this plans the way round what would otherwise trap them.
std::vector<Waypoint> detour(std::vector<Waypoint> w, const std::vector<Obstacle>& obs, double margin_m,
                             double half_width_m) {
  for (int pass = 0; pass < 8; ++pass) {
    bool changed = false;
    for (std::size_t i = 1; i < w.size() && !changed; ++i) {
      const Obstacle* o = nullptr;
      if (segment_clear(w[i - 1], w[i], obs, margin_m, &o)) continue;
      const double ext = o->shape == Obstacle::Shape::Cylinder
                             ? o->radius_m
                             : 0.5 * (std::abs(std::cos(o->yaw_rad)) * o->size_y_m + std::abs(std::sin(o->yaw_rad)) * o->size_x_m);
      const double left = o->y_m + ext + margin_m + 0.1, right = o->y_m - ext - margin_m - 0.1;
      const double y = std::clamp((half_width_m - left) >= (right + half_width_m) ? left : right, -half_width_m,
                                  half_width_m);
      // Two waypoints, before and after the obstacle along the way.
      const double ext_x = o->shape == Obstacle::Shape::Cylinder
                               ? o->radius_m
                               : 0.5 * (std::abs(std::cos(o->yaw_rad)) * o->size_x_m + std::abs(std::sin(o->yaw_rad)) * o->size_y_m);
      const double dir = w[i].x_m >= w[i - 1].x_m ? 1.0 : -1.0, dx = ext_x + margin_m;
      const Waypoint a{o->x_m - dir * dx, y, w[i].speed_mps, 0}, b{o->x_m + dir * dx, y, w[i].speed_mps, 0};
      w.insert(w.begin() + long(i), {a, b});
      changed = true;
    }
    if (!changed) break;
  }
  return w;
}
}  // namespace

SuiteSpec load_suite(const std::string& file) {
  const ConfigReader cfg = ConfigReader::load(file);
  cfg.allow_only({"seed", "families", "vary"});
  SuiteSpec s;
  s.file = file;
  cfg.get("seed", s.seed);
  if (!cfg.has("families") || !cfg.node()["families"].IsSequence() || cfg.node()["families"].size() == 0)
    cfg.fail("families", "a suite needs a non-empty list of {scenario, weight}");
  const YAML::Node fams = cfg.node()["families"];
  for (std::size_t i = 0; i < fams.size(); ++i) {
    const ConfigReader f(fams[i], file, "families[" + std::to_string(i) + "]");
    f.allow_only({"scenario", "weight"});
    if (!f.has("scenario")) f.fail("scenario", "missing scenario file");
    const fs::path p = fs::path(file).parent_path() / f.get_or<std::string>("scenario", "");
    if (!fs::is_regular_file(p)) f.fail("scenario", "file not found: " + p.string());
    const double w = f.get_or("weight", 1.0);
    if (!(w > 0) || !std::isfinite(w)) f.fail("weight", "must be positive");
    s.scenario_files.push_back(p.string());
    s.weights.push_back(w);
  }
  const ConfigReader v = cfg.child("vary");
  v.allow_only({"target_speed_scale", "pedestrian_speed_scale", "extra_pedestrians_max", "recolour",
                "laser_noise_sigma_m", "odometry_slip_sigma", "lighting_variation", "duration_scale"});
  s.target_speed_scale = read_range(v, "target_speed_scale", s.target_speed_scale);
  s.pedestrian_speed_scale = read_range(v, "pedestrian_speed_scale", s.pedestrian_speed_scale);
  v.get("extra_pedestrians_max", s.extra_pedestrians_max);
  if (s.extra_pedestrians_max < 0 || s.extra_pedestrians_max > 50) v.fail("extra_pedestrians_max", "must be 0..50");
  v.get("recolour", s.recolour);
  s.laser_noise_sigma_m = read_range(v, "laser_noise_sigma_m", s.laser_noise_sigma_m);
  s.odometry_slip_sigma = read_range(v, "odometry_slip_sigma", s.odometry_slip_sigma);
  s.lighting_variation = read_range(v, "lighting_variation", s.lighting_variation);
  v.get("duration_scale", s.duration_scale);
  if (!(s.duration_scale > 0 && s.duration_scale <= 1)) v.fail("duration_scale", "must be in (0, 1]");
  if (s.target_speed_scale.lo <= 0) v.fail("target_speed_scale", "must be positive");
  if (s.pedestrian_speed_scale.lo <= 0) v.fail("pedestrian_speed_scale", "must be positive");
  if (s.laser_noise_sigma_m.lo < 0) v.fail("laser_noise_sigma_m", "must not be negative");
  if (s.odometry_slip_sigma.lo < 0) v.fail("odometry_slip_sigma", "must not be negative");
  if (s.lighting_variation.lo < 0 || s.lighting_variation.hi >= 1) v.fail("lighting_variation", "must be in [0, 1)");
  return s;
}

SuiteItem suite_item(const SuiteSpec& suite, const std::vector<Scenario>& families, std::size_t index) {
  Rng rng(derive_seed(suite.seed, index, 1));
  std::discrete_distribution<std::size_t> pick(suite.weights.begin(), suite.weights.end());
  const std::size_t f = pick(rng);
  SuiteItem item;
  Scenario s = families[f];
  s.duration_s = std::max(2.0, s.duration_s * suite.duration_scale);
  const double ts = draw(rng, suite.target_speed_scale), ps = draw(rng, suite.pedestrian_speed_scale);
  for (auto& p : s.people)
    for (auto& w : p.waypoints) w.speed_mps = std::clamp(w.speed_mps * (p.target ? ts : ps), 0.02, 4.9);
  if (suite.recolour) {
    const Clothes old = s.people[0].clothes;
    const Rgb shirt = random_colour(rng, true), trousers = random_colour(rng, false);
    for (auto& p : s.people) {
      if (same(p.clothes.shirt, old.shirt)) p.clothes.shirt = shirt;
      if (same(p.clothes.trousers, old.trousers)) p.clothes.trousers = trousers;
    }
    for (auto& o : s.obstacles)
      if (same(o.colour, old.shirt)) o.colour = shirt;
  }
  s.laser.noise_sigma_m = draw(rng, suite.laser_noise_sigma_m);
  s.odometry.slip_sigma = draw(rng, suite.odometry_slip_sigma);
  s.camera.lighting_variation = draw(rng, suite.lighting_variation);
  if (!s.use_map && suite.extra_pedestrians_max > 0) {
    const int extra = std::uniform_int_distribution<int>(0, suite.extra_pedestrians_max)(rng);
    std::uniform_real_distribution<double> U(0, 1);
    const double L = s.corridor.length_m, half = 0.5 * s.corridor.width_m - 0.45;
    for (int e = 0; e < extra && half > 0; ++e) {
      PersonSpec p;
      p.field = "extra pedestrian " + std::to_string(e);
      p.clothes.shirt = random_colour(rng, true);
      p.clothes.trousers = random_colour(rng, false);
      p.height_m = 1.55 + 0.35 * U(rng);
      // Real appearance where the family uses it (each walker gets its own crop).
      if (s.people.front().appearance == "inria") p.appearance = "inria";
      const bool towards = U(rng) < 0.5;
      const double y0 = (2 * U(rng) - 1) * half, y1 = (2 * U(rng) - 1) * half;
      const double x0 = towards ? L - 0.5 : 0.5 + 0.5 * U(rng), x1 = towards ? 0.5 : L - 0.5;
      const double v = (0.8 + 0.6 * U(rng)) * ps;
      p.waypoints = detour({{x0, y0, v, 0}, {x1, y1, v, 0}}, s.obstacles, p.body_radius_m + 0.05, half);
      p.start_s = s.duration_s * 0.6 * U(rng);
      p.leave_at_end = true;
      if (clear_of(p.waypoints, s.obstacles, p.body_radius_m + 0.05)) s.people.push_back(p);
    }
  }
  s.name = s.family + "-" + std::to_string(index);
  char name[64];
  std::snprintf(name, sizeof name, "%03zu-", index);
  item.file_name = name + s.family + ".h5";
  item.seed = derive_seed(suite.seed, index, 2);
  item.scenario = std::move(s);
  return item;
}

std::vector<std::string> simulate_suite(const SuiteSpec& suite, std::size_t count, const std::string& out_dir,
                                        int threads, const std::string& data_dir, bool camera) {
  fs::create_directories(out_dir);
  std::vector<Scenario> families;
  for (const auto& f : suite.scenario_files) families.push_back(load_scenario(f));
  std::vector<std::string> paths(count);
  Progress progress("simulate", count);
  std::exception_ptr error;
  SimOptions opt;
  opt.data_dir = data_dir;
  opt.camera = camera;
#pragma omp parallel for schedule(dynamic) num_threads(std::max(1, threads))
  for (long i = 0; i < long(count); ++i) {
    try {
      const SuiteItem item = suite_item(suite, families, std::size_t(i));
      Log log = simulate(item.scenario, item.seed, opt);
      log.info.attributes["suite_index"] = std::to_string(i);
      log.info.attributes["suite"] = fs::path(suite.file).filename().string();
      const std::string path = (fs::path(out_dir) / item.file_name).string();
      // The HDF5 C library is not built thread-safe: one writer at a time.
#pragma omp critical(tagalong_hdf5)
      io::write_log_hdf5(log, path);
      paths[std::size_t(i)] = path;
      progress.tick();
    } catch (...) {
#pragma omp critical(tagalong_sim_error)
      if (!error) error = std::current_exception();
    }
  }
  progress.finish();
  if (error) std::rethrow_exception(error);
  return paths;
}

}  // namespace tagalong::sim
