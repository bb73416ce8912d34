#include "experiments/sim/simulator.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "experiments/sim/appearance.hpp"
#include "experiments/sim/camera_render.hpp"
#include "experiments/sim/crowd.hpp"
#include "experiments/sim/return_planner.hpp"
#include "experiments/sim/laser_sim.hpp"
#include "experiments/sim/robot_motion.hpp"
#include "experiments/sim/trajectory_file.hpp"
#include "io/map_io.hpp"

namespace tagalong::sim {
namespace fs = std::filesystem;

namespace {

std::string fmt_xy(const Eigen::Vector2d& p) {
  std::ostringstream s;
  s.precision(3);
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

std::string resolve_file(const Scenario& s, const SimOptions& opt, const std::string& f, const std::string& field) {
  std::vector<fs::path> tried;
  const fs::path p(f);
  if (p.is_absolute()) tried.push_back(p);
  else {
    tried.push_back(fs::path(s.file).parent_path() / p);
    if (!opt.data_dir.empty()) tried.push_back(fs::path(opt.data_dir) / p);
    tried.push_back(p);
  }
  for (const auto& t : tried)
    if (fs::is_regular_file(t)) return t.string();
  std::string list;
  for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t.string();
  throw InputError(s.file, field, "file not found (looked for " + list + ")");
}

std::vector<Key> replay_keys(const Scenario& s, const SimOptions& opt, const PersonSpec& p) {
  const std::string field = p.field + ".trajectory";
  const std::string path = resolve_file(s, opt, p.trajectory.file, field + ".file");
  std::map<int, ObsmatTrack> tracks;
  try {
    tracks = read_obsmat(path);
  } catch (const InputError& e) {
    throw InputError(s.file, field + ".file", std::string("trajectory does not parse: ") + e.what());
  }
  const auto it = tracks.find(p.trajectory.id);
  if (it == tracks.end())
    throw InputError(s.file, field + ".id", "no pedestrian " + std::to_string(p.trajectory.id) + " in " + path);
  const TrajectorySpec& t = p.trajectory;
  auto keys = map_track(it->second, t.offset_x_m, t.offset_y_m, t.rotation_rad, t.t0_s, t.t1_s, t.start_s);
  if (keys.size() < 2) throw InputError(s.file, field + ".t0_s", "fewer than two samples in the time window");
  return keys;
}

void check_path(const Scenario& s, const SimWorld& w, std::size_t i) {
  const PersonSpec& p = w.specs[i];
  const PersonMotion& m = w.people[i];
  const double r = p.body_radius_m;
  const std::string field = p.replay ? p.field + ".trajectory" : p.field + ".path";
  const PersonPose first = m.at(m.start_s());
  if (w.world.disc_hits_wall(first.pos_m.x(), first.pos_m.y(), r))
    throw InputError(s.file, p.replay ? field : field + "[0]",
                     "person starts inside a wall at " + fmt_xy(first.pos_m));
  const double t_end = m.end_s();
  for (double t = m.start_s(); t <= t_end + 1e-9; t += 0.02) {
    const PersonPose q = m.at(t);
    if (!q.exists) continue;
    if (w.world.disc_hits_wall(q.pos_m.x(), q.pos_m.y(), r))
      throw InputError(s.file, field, "path passes through a wall near " + fmt_xy(q.pos_m));
    const int ob = w.world.disc_hits_obstacle(q.pos_m.x(), q.pos_m.y(), r, t);
    if (ob >= 0)
      throw InputError(s.file, field,
                       "path passes through world.obstacles[" + std::to_string(ob) + "] near " + fmt_xy(q.pos_m));
  }
}

}  // namespace

SimWorld build_sim_world(const Scenario& s, const SimOptions& opt) {
  SimWorld w;
  w.world.grid = s.use_map ? io::read_map(resolve_file(s, opt, s.map_file, "world.map"))
                            : make_corridor_grid(s.corridor);
  w.world.obstacles = s.obstacles;
  w.world.wall_height_m = s.wall_height_m;
  w.world.wall_material = s.wall_material;
  if (s.wall_material == "metal") w.world.wall_colour = {150, 158, 165};
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    const double r = o.shape == Obstacle::Shape::Cylinder ? o.radius_m : 0.5 * std::min(o.size_x_m, o.size_y_m);
    if (w.world.disc_hits_wall(o.x_m, o.y_m, std::min(r, 0.05)))
      throw InputError(s.file, "world.obstacles[" + std::to_string(i) + "].x_m", "obstacle stands inside a wall");
  }
  w.specs = s.people;
  for (const PersonSpec& p : s.people) {
    std::vector<Key> keys = p.replay ? replay_keys(s, opt, p) : PersonMotion::keys_from_waypoints(p.waypoints, p.start_s);
    w.people.emplace_back(std::move(keys), p.leave_at_end, s.gait);
  }
  for (std::size_t i = 0; i < w.people.size(); ++i) check_path(s, w, i);
  if (w.world.disc_hits_wall(s.robot_start.x_m, s.robot_start.y_m, 0.2))
    throw InputError(s.file, "robot.x_m", "robot starts inside a wall");
  return w;
}

namespace {

PersonState person_state(int id, const PersonPose& p, const Pose2& robot) {
  PersonState st;
  st.id = id;
  const Eigen::Vector2d rel = robot.inverse() * p.pos_m;
  st.x_m = rel.x();
  st.y_m = rel.y();
  // Ground velocity of the person, expressed in the robot's axes.
  const double c = std::cos(robot.theta_rad), sn = std::sin(robot.theta_rad);
  st.vx_mps = c * p.vel_mps.x() + sn * p.vel_mps.y();
  st.vy_mps = -sn * p.vel_mps.x() + c * p.vel_mps.y();
  return st;
}

std::string rgb_text(const Rgb& c) {
  return std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b);
}

}  // namespace

Log simulate(const Scenario& s, std::uint64_t seed, const SimOptions& opt) {
  SimWorld w = build_sim_world(s, opt);
  const GridRayCaster caster(w.world.grid);
  LaserScene scene{&caster, &w.world.obstacles, 0.5 * s.gait.leg_diameter_m};
  Rng laser_rng(derive_seed(seed, 1));
  RobotMotion robot(s.robot_start, s.robot, s.odometry, derive_seed(seed, 2));

  Log log;
  log.info.format = "sim";
  log.info.source_path = s.file;
  log.info.name = s.name;
  auto& at = log.info.attributes;
  at["family"] = s.family;
  at["seed"] = std::to_string(seed);
  at["scenario"] = fs::path(s.file).filename().string();
  at["generator"] = "tagalong simulate v1";
  at["target_shirt_rgb"] = rgb_text(s.people[0].clothes.shirt);
  at["target_trousers_rgb"] = rgb_text(s.people[0].clothes.trousers);
  at["people"] = std::to_string(s.people.size());

  const double dt_scan = 1.0 / s.rate_hz;
  const int n_scans = int(std::floor(s.duration_s * s.rate_hz + 1e-9)) + 1;
  const int substeps = 5;
  const double dt = dt_scan / substeps;
  const PersonMotion& target = w.people[0];
  enum class Phase { Follow, Return, Home } phase = Phase::Follow;
  std::vector<PersonPose> poses(w.people.size());
  AvoidanceOptions avoid;
  avoid.enabled = s.avoid_collisions;
  Crowd crowd(w.people, w.world, avoid);
  std::vector<std::int16_t> owner;

  std::optional<CameraRenderer> renderer;
  std::vector<FigureStyle> styles;
  if (s.camera.enabled) {
    const Appearance look = choose_appearance(
        s, opt.data_dir.empty() ? std::string() : (fs::path(opt.data_dir) / "inria" / "pos").string(), seed,
        w.world.obstacles);
    styles = look.styles;
    std::string labels;
    for (const auto& l : look.labels) labels += (labels.empty() ? "" : ";") + l;
    at["appearance"] = labels;
    at["target_shirt_rgb"] = rgb_text(styles[0].clothes.shirt);
    at["target_trousers_rgb"] = rgb_text(styles[0].clothes.trousers);
    log.camera = camera_model(s.camera);
    renderer.emplace(w.world, caster, *log.camera, s.camera.lighting_variation, derive_seed(seed, 3));
  }
  std::optional<ReturnPlanner> planner;
  double next_frame_s = 0;
  cv::Mat frame_bgr;  // reused for every frame

  log.scans.reserve(n_scans);
  log.truth.reserve(n_scans);
  for (int k = 0; k < n_scans; ++k) {
    const double t = k * dt_scan;
    if (k > 0) {
      for (int j = 1; j <= substeps; ++j) {
        const double tau = t - dt_scan + j * dt;
        crowd.step(tau, dt, robot.pose().translation());
        if (phase == Phase::Follow) {
          const PersonPose tp = crowd.pose(0, tau);
          robot.step_follow(tp.exists ? &tp.pos_m : nullptr, dt);
          if (s.return_home && tau > target.end_s() + s.return_wait_s && std::abs(robot.v_mps()) < 0.02) {
            phase = Phase::Return;
            robot.begin_return();
            at["return_start_s"] = std::to_string(tau);
            if (s.return_planner == "laplace") {
              // Plan home on the map known now; pure pursuit on the trail if that fails.
              // The known map: walls and the obstacles there from the start
              // (what the outward way showed); later ones are found by the laser.
              planner.emplace(w.world, 0.0, robot.home());
              const auto path = planner->plan(robot.pose().translation());
              at["return_planner"] = path.empty() ? "laplace failed (" + planner->message + "), trail" : "laplace";
              if (!path.empty()) robot.set_return_path(path), at["return_path_0_m"] = path_text(path);
            } else {
              at["return_planner"] = "trail";
            }
          }
        } else if (phase == Phase::Return) {
          if (robot.step_return(dt)) {
            phase = Phase::Home;
            at["return_end_s"] = std::to_string(tau);
          }
        } else {
          robot.step_follow(nullptr, dt);
        }
      }
    }
    for (std::size_t i = 0; i < w.people.size(); ++i) poses[i] = crowd.pose(i, t);
    const Pose2 rp = robot.pose();
    log.scans.push_back(simulate_scan(scene, s.laser, rp, poses, t, laser_rng, owner));
    if (phase == Phase::Return && planner) {
      std::vector<Eigen::Vector2d> path;
      if (planner->sees_new_obstacle(log.scans.back(), rp, t, path)) {
        // A new obstacle in laser range: written into the map, re-planned from here.
        robot.set_return_path(path);
        const int n = planner->plans - 1;
        at["return_path_" + std::to_string(n) + "_m"] = path_text(path);
        at["return_replan_s"] += (at["return_replan_s"].empty() ? "" : ";") + std::to_string(t);
      }
    }

    OdometrySample od;
    od.stamp_s = t;
    od.pose = robot.odometry();
    od.v_mps = robot.v_mps();
    od.w_radps = robot.w_radps();
    log.odometry.push_back(od);
    log.scan_odometry.push_back(od.pose);
    log.reference_poses.push_back(rp);

    TruthFrame tf;
    tf.stamp_s = t;
    tf.robot_world = rp;
    tf.beam_owner = owner;
    std::vector<bool> hit(w.people.size(), false);
    for (auto o : owner)
      if (o >= 0) hit[o] = true;
    std::vector<int> slot(w.people.size(), -1);  // index into others, or -2 for the target
    for (std::size_t i = 0; i < w.people.size(); ++i) {
      if (!poses[i].exists) continue;
      PersonState st = person_state(int(i), poses[i], rp);
      if (i == 0) {
        tf.target = st;
        slot[i] = -2;
      } else {
        slot[i] = int(tf.others.size());
        tf.others.push_back(st);
        if (hit[i]) tf.other_in_view = true;
      }
    }
    if (renderer) {
      const std::vector<Billboard> figs = renderer->figures(rp, poses, styles, t);
      std::vector<PersonState*> states(w.people.size(), nullptr);
      for (std::size_t i = 0; i < w.people.size(); ++i)
        if (slot[i] == -2) states[i] = &*tf.target;
        else if (slot[i] >= 0) states[i] = &tf.others[std::size_t(slot[i])];
      renderer->boxes(rp, figs, w.people.size(), states);
      for (const PersonState& o : tf.others)
        if (o.visible_fraction > 0) tf.other_in_view = true;
      if (opt.camera && t >= next_frame_s - 1e-9) {
        renderer->render_into(rp, figs, frame_bgr);
        log.frames.push_back(encode_frame(frame_bgr, t, s.camera.jpeg_quality));
        next_frame_s += 1.0 / s.camera.rate_hz;
      }
    }
    log.truth.push_back(std::move(tf));
  }
  return log;
}

}  // namespace tagalong::sim
