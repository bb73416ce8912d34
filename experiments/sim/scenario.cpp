#include "experiments/sim/scenario.hpp"

#include <cmath>

namespace tagalong::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Items of a YAML sequence under `key`, each a reader whose errors say key[i].
std::vector<ConfigReader> items(const ConfigReader& c, const std::string& key) {
  std::vector<ConfigReader> out;
  if (!c.has(key)) return out;
  const YAML::Node n = c.node()[key];
  if (!n.IsSequence()) c.fail(key, "expected a list");
  for (std::size_t i = 0; i < n.size(); ++i)
    out.emplace_back(n[i], c.file(), c.key_path(key) + "[" + std::to_string(i) + "]");
  return out;
}

Rgb read_rgb(const ConfigReader& c, const std::string& key, Rgb fallback) {
  if (!c.has(key)) return fallback;
  std::vector<int> v;
  c.get(key, v);
  if (v.size() != 3) c.fail(key, "a colour is a list of three values [r, g, b] in 0..255");
  for (int x : v)
    if (x < 0 || x > 255) c.fail(key, "colour values must be in 0..255");
  return Rgb{std::uint8_t(v[0]), std::uint8_t(v[1]), std::uint8_t(v[2])};
}

void positive(const ConfigReader& c, const std::string& key, double v) {
  if (!(v > 0) || !std::isfinite(v)) c.fail(key, "must be a positive number");
}
void non_negative(const ConfigReader& c, const std::string& key, double v) {
  if (!(v >= 0) || !std::isfinite(v)) c.fail(key, "must be zero or positive");
}

double get_deg(const ConfigReader& c, const std::string& key, double fallback_rad) {
  double deg = fallback_rad / kDeg;
  c.get(key, deg);
  if (!std::isfinite(deg)) c.fail(key, "must be a finite angle in degrees");
  return deg * kDeg;
}

void read_world(const ConfigReader& w, Scenario& s) {
  w.allow_only({"corridor", "map", "obstacles", "wall_material", "wall_height_m"});
  if (w.has("corridor") && w.has("map")) w.fail("map", "give either corridor or map, not both");
  if (w.has("map")) {
    s.use_map = true;
    w.get("map", s.map_file);
  }
  const ConfigReader c = w.child("corridor");
  c.allow_only({"length_m", "width_m", "wall_thickness_m", "resolution_m", "doors"});
  CorridorSpec& k = s.corridor;
  c.get("length_m", k.length_m);
  c.get("width_m", k.width_m);
  c.get("wall_thickness_m", k.wall_thickness_m);
  c.get("resolution_m", k.resolution_m);
  positive(c, "length_m", k.length_m);
  positive(c, "width_m", k.width_m);
  positive(c, "wall_thickness_m", k.wall_thickness_m);
  positive(c, "resolution_m", k.resolution_m);
  if (k.length_m / k.resolution_m > 20000 || k.width_m > 100) c.fail("length_m", "corridor is too large");
  for (const ConfigReader& d : items(c, "doors")) {
    d.allow_only({"x_m", "width_m", "side", "room_depth_m", "room_width_m"});
    Doorway door;
    d.get("x_m", door.x_m);
    d.get("width_m", door.width_m);
    d.get("room_depth_m", door.room_depth_m);
    d.get("room_width_m", door.room_width_m);
    const std::string side = d.get_or<std::string>("side", "left");
    if (side != "left" && side != "right") d.fail("side", "must be left or right");
    door.left = side == "left";
    positive(d, "width_m", door.width_m);
    non_negative(d, "room_depth_m", door.room_depth_m);
    positive(d, "room_width_m", door.room_width_m);
    if (door.x_m < 0 || door.x_m > k.length_m) d.fail("x_m", "doorway lies outside the corridor");
    k.doors.push_back(door);
  }
  w.get("wall_material", s.wall_material);
  if (s.wall_material != "concrete" && s.wall_material != "metal")
    w.fail("wall_material", "must be concrete or metal");
  w.get("wall_height_m", s.wall_height_m);
  positive(w, "wall_height_m", s.wall_height_m);
  for (const ConfigReader& o : items(w, "obstacles")) {
    o.allow_only({"shape", "x_m", "y_m", "yaw_deg", "size_x_m", "size_y_m", "radius_m", "height_m", "colour",
                  "texture", "appear_s", "vanish_s"});
    Obstacle ob;
    const std::string shape = o.get_or<std::string>("shape", "box");
    if (shape != "box" && shape != "cylinder") o.fail("shape", "must be box or cylinder");
    ob.shape = shape == "box" ? Obstacle::Shape::Box : Obstacle::Shape::Cylinder;
    if (!o.has("x_m")) o.fail("x_m", "an obstacle needs a position");
    if (!o.has("y_m")) o.fail("y_m", "an obstacle needs a position");
    o.get("x_m", ob.x_m);
    o.get("y_m", ob.y_m);
    ob.yaw_rad = get_deg(o, "yaw_deg", 0.0);
    o.get("size_x_m", ob.size_x_m);
    o.get("size_y_m", ob.size_y_m);
    o.get("radius_m", ob.radius_m);
    o.get("height_m", ob.height_m);
    o.get("appear_s", ob.appear_s);
    o.get("vanish_s", ob.vanish_s);
    positive(o, "size_x_m", ob.size_x_m);
    positive(o, "size_y_m", ob.size_y_m);
    positive(o, "radius_m", ob.radius_m);
    positive(o, "height_m", ob.height_m);
    if (ob.vanish_s <= ob.appear_s) o.fail("vanish_s", "must be after appear_s");
    ob.colour = read_rgb(o, "colour", ob.colour);
    const std::string texture = o.get_or<std::string>("texture", "plain");
    if (texture != "plain" && texture != "target") o.fail("texture", "must be plain or target");
    ob.target_texture = texture == "target";
    s.obstacles.push_back(ob);
  }
}

PersonSpec read_person(const ConfigReader& p, std::size_t index) {
  p.allow_only({"role", "height_m", "body_radius_m", "clothes", "appearance", "inria_crop", "path", "start_s",
                "leave_at_end", "trajectory"});
  PersonSpec ps;
  ps.field = p.key_path("");
  ps.field.pop_back();  // "people[i]." -> "people[i]"
  const std::string role = p.get_or<std::string>("role", index == 0 ? "target" : "pedestrian");
  if (role != "target" && role != "pedestrian") p.fail("role", "must be target or pedestrian");
  ps.target = role == "target";
  p.get("height_m", ps.height_m);
  if (!(ps.height_m > 0.5 && ps.height_m < 2.5)) p.fail("height_m", "a person is 0.5 to 2.5 m tall");
  p.get("body_radius_m", ps.body_radius_m);
  positive(p, "body_radius_m", ps.body_radius_m);
  const ConfigReader cl = p.child("clothes");
  cl.allow_only({"shirt", "trousers", "skin", "hair"});
  ps.clothes.shirt = read_rgb(cl, "shirt", ps.clothes.shirt);
  ps.clothes.trousers = read_rgb(cl, "trousers", ps.clothes.trousers);
  ps.clothes.skin = read_rgb(cl, "skin", ps.clothes.skin);
  ps.clothes.hair = read_rgb(cl, "hair", ps.clothes.hair);
  p.get("appearance", ps.appearance);
  if (ps.appearance != "procedural" && ps.appearance != "inria" && ps.appearance != "like_target")
    p.fail("appearance", "must be procedural, inria or like_target");
  if (ps.appearance == "like_target" && index == 0) p.fail("appearance", "the target cannot look like itself");
  p.get("inria_crop", ps.inria_crop);
  if (!ps.inria_crop.empty() && ps.appearance != "inria") p.fail("inria_crop", "needs appearance: inria");
  if (ps.inria_crop.find('/') != std::string::npos) p.fail("inria_crop", "a file name in inria/pos, not a path");
  p.get("start_s", ps.start_s);
  non_negative(p, "start_s", ps.start_s);
  p.get("leave_at_end", ps.leave_at_end);
  if (p.has("path") && p.has("trajectory")) p.fail("trajectory", "give either path or trajectory, not both");
  if (!p.has("path") && !p.has("trajectory")) p.fail("path", "a person needs a path or a trajectory");
  for (const ConfigReader& w : items(p, "path")) {
    w.allow_only({"x_m", "y_m", "speed_mps", "pause_s"});
    Waypoint wp;
    if (!w.has("x_m") || !w.has("y_m")) w.fail("x_m", "a waypoint needs x_m and y_m");
    w.get("x_m", wp.x_m);
    w.get("y_m", wp.y_m);
    w.get("speed_mps", wp.speed_mps);
    w.get("pause_s", wp.pause_s);
    if (!std::isfinite(wp.x_m) || !std::isfinite(wp.y_m)) w.fail("x_m", "must be finite");
    if (!(wp.speed_mps > 0.01 && wp.speed_mps < 5.0)) w.fail("speed_mps", "walking speed must be in 0.01..5 m/s");
    non_negative(w, "pause_s", wp.pause_s);
    ps.waypoints.push_back(wp);
  }
  if (p.has("path") && ps.waypoints.empty()) p.fail("path", "needs at least one waypoint");
  if (p.has("trajectory")) {
    const ConfigReader t = p.child("trajectory");
    t.allow_only({"file", "id", "offset_m", "rotation_deg", "t0_s", "t1_s", "start_s"});
    ps.replay = true;
    TrajectorySpec& tr = ps.trajectory;
    if (!t.has("file")) t.fail("file", "a trajectory needs a file");
    if (!t.has("id")) t.fail("id", "a trajectory needs the pedestrian id in the file");
    t.get("file", tr.file);
    t.get("id", tr.id);
    std::vector<double> off{0, 0};
    t.get("offset_m", off);
    if (off.size() != 2) t.fail("offset_m", "an offset is [x, y]");
    tr.offset_x_m = off[0];
    tr.offset_y_m = off[1];
    tr.rotation_rad = get_deg(t, "rotation_deg", 0.0);
    t.get("t0_s", tr.t0_s);
    t.get("t1_s", tr.t1_s);
    t.get("start_s", tr.start_s);
    if (tr.t1_s <= tr.t0_s) t.fail("t1_s", "must be after t0_s");
  }
  return ps;
}

}  // namespace

Scenario parse_scenario(const ConfigReader& cfg) {
  cfg.allow_only({"name", "family", "seed", "duration_s", "rate_hz", "world", "people", "robot", "odometry",
                  "laser", "camera", "gait", "avoid_collisions"});
  Scenario s;
  cfg.get("avoid_collisions", s.avoid_collisions);
  s.file = cfg.file();
  cfg.get("name", s.name);
  cfg.get("family", s.family);
  if (s.name.empty()) s.name = s.family;
  cfg.get("seed", s.seed);
  cfg.get("duration_s", s.duration_s);
  cfg.get("rate_hz", s.rate_hz);
  if (!(s.duration_s > 0 && s.duration_s <= 3600)) cfg.fail("duration_s", "must be in (0, 3600] s");
  if (!(s.rate_hz > 0 && s.rate_hz <= 100)) cfg.fail("rate_hz", "must be in (0, 100] Hz");
  read_world(cfg.child("world"), s);

  const auto people = items(cfg, "people");
  if (people.empty()) cfg.fail("people", "a scenario needs at least the target person");
  for (std::size_t i = 0; i < people.size(); ++i) s.people.push_back(read_person(people[i], i));
  int targets = 0;
  for (const auto& p : s.people) targets += p.target;
  if (targets != 1) cfg.fail("people", "exactly one person must have role: target");
  if (!s.people.front().target) cfg.fail("people", "the target must be the first person");

  const ConfigReader r = cfg.child("robot");
  r.allow_only({"x_m", "y_m", "theta_deg", "max_speed_mps", "max_turn_radps", "max_accel_mps2",
                "follow_distance_m", "speed_gain", "turn_gain", "return_home", "return_wait_s", "return_planner"});
  r.get("return_planner", s.return_planner);
  if (s.return_planner != "laplace" && s.return_planner != "trail") r.fail("return_planner", "must be laplace or trail");
  r.get("x_m", s.robot_start.x_m);
  r.get("y_m", s.robot_start.y_m);
  s.robot_start.theta_rad = get_deg(r, "theta_deg", 0.0);
  r.get("max_speed_mps", s.robot.max_speed_mps);
  r.get("max_turn_radps", s.robot.max_turn_radps);
  r.get("max_accel_mps2", s.robot.max_accel_mps2);
  r.get("follow_distance_m", s.robot.follow_distance_m);
  r.get("speed_gain", s.robot.speed_gain);
  r.get("turn_gain", s.robot.turn_gain);
  r.get("return_home", s.return_home);
  r.get("return_wait_s", s.return_wait_s);
  positive(r, "max_speed_mps", s.robot.max_speed_mps);
  positive(r, "max_turn_radps", s.robot.max_turn_radps);
  positive(r, "max_accel_mps2", s.robot.max_accel_mps2);
  positive(r, "follow_distance_m", s.robot.follow_distance_m);
  non_negative(r, "return_wait_s", s.return_wait_s);

  const ConfigReader o = cfg.child("odometry");
  o.allow_only({"slip_sigma", "scale_error", "drift_radps", "turn_sigma"});
  o.get("slip_sigma", s.odometry.slip_sigma);
  o.get("scale_error", s.odometry.scale_error);
  o.get("drift_radps", s.odometry.drift_radps);
  o.get("turn_sigma", s.odometry.turn_sigma);
  non_negative(o, "slip_sigma", s.odometry.slip_sigma);
  non_negative(o, "turn_sigma", s.odometry.turn_sigma);

  const ConfigReader l = cfg.child("laser");
  l.allow_only({"beams", "fov_deg", "max_range_m", "min_range_m", "noise_sigma_m", "mixed_pixel_prob",
                "mixed_edge_m", "mount_x_m", "height_m"});
  l.get("beams", s.laser.beams);
  s.laser.fov_rad = get_deg(l, "fov_deg", s.laser.fov_rad);
  l.get("max_range_m", s.laser.max_range_m);
  l.get("min_range_m", s.laser.min_range_m);
  l.get("noise_sigma_m", s.laser.noise_sigma_m);
  l.get("mixed_pixel_prob", s.laser.mixed_pixel_prob);
  l.get("mixed_edge_m", s.laser.mixed_edge_m);
  l.get("mount_x_m", s.laser.mount_x_m);
  l.get("height_m", s.laser.height_m);
  if (s.laser.beams < 2 || s.laser.beams > 10000) l.fail("beams", "must be 2..10000");
  if (!(s.laser.fov_rad > 0 && s.laser.fov_rad <= 2 * M_PI)) l.fail("fov_deg", "must be in (0, 360]");
  positive(l, "max_range_m", s.laser.max_range_m);
  non_negative(l, "min_range_m", s.laser.min_range_m);
  non_negative(l, "noise_sigma_m", s.laser.noise_sigma_m);
  if (!(s.laser.mixed_pixel_prob >= 0 && s.laser.mixed_pixel_prob <= 1)) l.fail("mixed_pixel_prob", "must be in 0..1");
  positive(l, "height_m", s.laser.height_m);

  const ConfigReader c = cfg.child("camera");
  c.allow_only({"enabled", "width_px", "height_px", "hfov_deg", "x_m", "y_m", "z_m", "yaw_deg", "pitch_deg",
                "roll_deg", "rate_hz", "jpeg_quality", "lighting_variation"});
  CameraSpec& cs = s.camera;
  c.get("enabled", cs.enabled);
  c.get("width_px", cs.width_px);
  c.get("height_px", cs.height_px);
  cs.hfov_rad = get_deg(c, "hfov_deg", cs.hfov_rad);
  c.get("x_m", cs.x_m);
  c.get("y_m", cs.y_m);
  c.get("z_m", cs.z_m);
  cs.yaw_rad = get_deg(c, "yaw_deg", 0.0);
  cs.pitch_rad = get_deg(c, "pitch_deg", 0.0);
  cs.roll_rad = get_deg(c, "roll_deg", 0.0);
  // Beyond these the level camera the picture is rendered through would need
  // to see behind itself.
  if (std::abs(cs.pitch_rad) > 45 * kDeg) c.fail("pitch_deg", "must be within +-45 deg");
  if (std::abs(cs.roll_rad) > 30 * kDeg) c.fail("roll_deg", "must be within +-30 deg");
  c.get("rate_hz", cs.rate_hz);
  c.get("jpeg_quality", cs.jpeg_quality);
  c.get("lighting_variation", cs.lighting_variation);
  if (cs.enabled) {
    // A camera that sees nothing is a scenario error, not an empty video.
    if (cs.width_px < 16 || cs.height_px < 16 || cs.width_px > 4096 || cs.height_px > 4096)
      c.fail(cs.width_px < 16 || cs.width_px > 4096 ? "width_px" : "height_px", "image size must be 16..4096 px");
    if (!(cs.hfov_rad > 1 * kDeg && cs.hfov_rad < 170 * kDeg))
      c.fail("hfov_deg", "the camera sees nothing: horizontal view must be in (1, 170) deg");
    if (!(cs.z_m > 0.05 && cs.z_m < s.wall_height_m))
      c.fail("z_m", "the camera sees nothing: it must sit between the floor and the ceiling");
    if (!(cs.rate_hz > 0 && cs.rate_hz <= s.rate_hz)) c.fail("rate_hz", "must be in (0, rate_hz of the scan]");
    if (cs.jpeg_quality < 1 || cs.jpeg_quality > 100) c.fail("jpeg_quality", "must be 1..100");
    if (!(cs.lighting_variation >= 0 && cs.lighting_variation < 1)) c.fail("lighting_variation", "must be in 0..1");
  }

  const ConfigReader g = cfg.child("gait");
  g.allow_only({"leg_diameter_m", "hip_width_m", "hip_height_m", "stride_k"});
  g.get("leg_diameter_m", s.gait.leg_diameter_m);
  g.get("hip_width_m", s.gait.hip_width_m);
  g.get("hip_height_m", s.gait.hip_height_m);
  g.get("stride_k", s.gait.stride_k);
  positive(g, "leg_diameter_m", s.gait.leg_diameter_m);
  positive(g, "hip_height_m", s.gait.hip_height_m);
  positive(g, "stride_k", s.gait.stride_k);
  s.gait.sensor_height_m = s.laser.height_m;
  return s;
}

Scenario load_scenario(const std::string& file) { return parse_scenario(ConfigReader::load(file)); }

}  // namespace tagalong::sim
