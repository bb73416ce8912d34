#include "tracking/tracker_options.hpp"

#include <cmath>

#include "tracking/fusion.hpp"
#include "tracking/region_scorer.hpp"

namespace tagalong::tracking {

TrackerOptions TrackerOptions::from_yaml(const ConfigReader& root) {
  TrackerOptions o;
  o.laser = laser::LaserOptions::from_yaml(root.child("laser"));
  const ConfigReader c = root.child("tracking");
  c.allow_only({"cues", "d_a_mm", "eval_scope", "eval_radius_m", "color_samples", "lost_support_min",
                "lost_frames", "reacquire_min_c", "seed", "person", "particle_filter", "hog_snap", "hog_path",
                "hog_box_scale", "hog_box_raise", "hog_min_visible", "fusion_axis", "fusion_stats", "fusion_scale", "region_centre_radius_m", "hog_shifts"});
  std::string cues = o.cues.name();
  c.get("cues", cues);
  o.cues = CueSet::parse(cues, c.file(), c.key_path("cues"));
  c.get("d_a_mm", o.d_a_mm);
  c.get("eval_scope", o.eval_scope);
  c.get("eval_radius_m", o.eval_radius_m);
  c.get("color_samples", o.color_samples);
  c.get("lost_support_min", o.lost_support_min);
  c.get("lost_frames", o.lost_frames);
  c.get("reacquire_min_c", o.reacquire_min_c);
  c.get("seed", o.seed);
  c.get("hog_snap", o.hog_snap);
  c.get("hog_path", o.hog_path);
  c.get("hog_box_scale", o.hog_box_scale);
  c.get("hog_box_raise", o.hog_box_raise);
  c.get("hog_min_visible", o.hog_min_visible);
  if (c.has("fusion_axis"))
    o.fusion_axis = parse_fusion_axis(c.get_or<std::string>("fusion_axis", ""), c.file(), c.key_path("fusion_axis"));
  if (c.has("fusion_stats"))
    o.fusion_stats = parse_fusion_stats(c.get_or<std::string>("fusion_stats", ""), c.file(), c.key_path("fusion_stats"));
  if (c.has("fusion_scale"))
    o.fusion_scale = parse_fusion_scale(c.get_or<std::string>("fusion_scale", ""), c.file(), c.key_path("fusion_scale"));
  c.get("region_centre_radius_m", o.region_centre_radius_m);
  c.get("hog_shifts", o.hog_shifts);
  if (o.hog_shifts < 0 || o.hog_shifts > 8) c.fail("hog_shifts", "must be 0..8");
  if (!(o.region_centre_radius_m >= 0 && o.region_centre_radius_m <= 2)) c.fail("region_centre_radius_m", "must be in [0, 2]");
  if (!(o.hog_box_scale >= 0.5 && o.hog_box_scale <= 3)) c.fail("hog_box_scale", "must be in [0.5, 3]");
  if (!(o.hog_box_raise >= -0.5 && o.hog_box_raise <= 0.5)) c.fail("hog_box_raise", "must be in [-0.5, 0.5]");
  if (!(o.hog_min_visible >= 0 && o.hog_min_visible <= 1)) c.fail("hog_min_visible", "must be in [0, 1]");
  parse_hog_path(o.hog_path, c.file(), c.key_path("hog_path"));
  if (o.hog_snap < 0) c.fail("hog_snap", "must be >= 0");
  const ConfigReader p = c.child("person");
  p.allow_only({"height_m", "width_m", "min_height_px", "min_visible"});
  p.get("height_m", o.region.height_m);
  p.get("width_m", o.region.width_m);
  p.get("min_height_px", o.region.min_height_px);
  p.get("min_visible", o.region.min_visible);
  const ConfigReader f = c.child("particle_filter");
  f.allow_only({"particles", "sigma_mm", "init_spread_m", "process_noise_m", "max_speed_mps", "velocity_gain"});
  f.get("particles", o.pf.particles);
  f.get("sigma_mm", o.pf.sigma_mm);
  f.get("init_spread_m", o.pf.init_spread_m);
  f.get("process_noise_m", o.pf.process_noise_m);
  f.get("max_speed_mps", o.pf.max_speed_mps);
  f.get("velocity_gain", o.pf.velocity_gain);
  if (!(o.pf.velocity_gain > 0 && o.pf.velocity_gain <= 1)) f.fail("velocity_gain", "must be in (0, 1]");

  auto pos = [&](const ConfigReader& r, const char* key, double v) {
    if (!std::isfinite(v) || v <= 0) r.fail(key, "must be a positive number");
  };
  pos(c, "d_a_mm", o.d_a_mm);
  pos(c, "eval_radius_m", o.eval_radius_m);
  pos(p, "height_m", o.region.height_m);
  pos(p, "width_m", o.region.width_m);
  pos(f, "sigma_mm", o.pf.sigma_mm);
  if (o.eval_scope != "near" && o.eval_scope != "all") c.fail("eval_scope", "must be 'near' or 'all'");
  if (o.color_samples < 0) c.fail("color_samples", "must be >= 0 (0 = every pixel)");
  if (o.lost_frames < 1) c.fail("lost_frames", "must be >= 1");
  if (o.pf.particles < 1 || o.pf.particles > 1000000) f.fail("particles", "must be 1..1000000");
  if (!(o.pf.init_spread_m >= 0) || !(o.pf.process_noise_m >= 0) || !(o.pf.max_speed_mps > 0))
    f.fail("process_noise_m", "noise must be >= 0 and max_speed_mps > 0");
  return o;
}

}  // namespace tagalong::tracking
