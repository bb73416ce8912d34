#include "laser/laser_options.hpp"

#include <cmath>

namespace tagalong::laser {

std::vector<LegTemplate> LaserOptions::default_templates() {
  // The seven stances of ref. [5] as we read Fig. 6: closed, open, left and
  // right forward (short step), left and right forward (long stride), and one
  // leg hiding the other. +lateral = left.
  return {
      {"closed", {{0.06, 0.0}, {-0.06, 0.0}}},
      {"open", {{0.15, 0.0}, {-0.15, 0.0}}},
      {"left_forward", {{0.10, 0.0}, {-0.10, 0.15}}},
      {"right_forward", {{0.10, 0.15}, {-0.10, 0.0}}},
      {"left_stride", {{0.12, 0.0}, {-0.12, 0.30}}},
      {"right_stride", {{0.12, 0.30}, {-0.12, 0.0}}},
      {"single", {{0.0, 0.0}}},
  };
}

LaserOptions LaserOptions::from_yaml(const ConfigReader& c) {
  c.allow_only({"leg_gap_m", "t_max_mm", "leg_radius_m", "gap_min_depth_m", "sample_bin_m", "per_beam_score", "templates",
                "background_mm"});
  LaserOptions o;
  c.get("leg_gap_m", o.leg_gap_m);
  c.get("t_max_mm", o.t_max_mm);
  c.get("background_mm", o.background_mm);
  c.get("leg_radius_m", o.leg_radius_m);
  c.get("gap_min_depth_m", o.gap_min_depth_m);
  c.get("sample_bin_m", o.sample_bin_m);
  c.get("per_beam_score", o.per_beam_score);
  if (c.has("templates")) {
    const YAML::Node n = c.node()["templates"];
    if (!n.IsSequence() || n.size() == 0) c.fail("templates", "expected a non-empty list of templates");
    o.templates.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      const ConfigReader t(n[i], c.file(), c.key_path("templates[" + std::to_string(i) + "]"));
      t.allow_only({"name", "legs"});
      LegTemplate lt;
      t.get("name", lt.name);
      if (!t.has("legs") || !t.node()["legs"].IsSequence() || t.node()["legs"].size() == 0)
        t.fail("legs", "expected a non-empty list of [lateral_m, depth_m] pairs");
      for (const auto& leg : t.node()["legs"]) {
        if (!leg.IsSequence() || leg.size() != 2) t.fail("legs", "each leg is [lateral_m, depth_m]");
        try {
          lt.legs.push_back({leg[0].as<double>(), leg[1].as<double>()});
        } catch (const YAML::Exception&) {
          t.fail("legs", "leg values must be numbers");
        }
      }
      o.templates.push_back(lt);
    }
  }
  o.validate(c.file());
  return o;
}

void LaserOptions::validate(const std::string& file) const {
  auto pos = [&](double v, const char* key) {
    if (!std::isfinite(v) || v <= 0) throw InputError(file, std::string("laser.") + key, "must be a positive number");
  };
  pos(leg_gap_m, "leg_gap_m");
  pos(t_max_mm, "t_max_mm");
  pos(leg_radius_m, "leg_radius_m");
  if (!(background_mm >= 0 && background_mm <= t_max_mm))
    throw InputError(file, "laser.background_mm", "must be in [0, t_max_mm] (0 = t_max_mm)");
  pos(sample_bin_m, "sample_bin_m");
  if (!std::isfinite(gap_min_depth_m) || gap_min_depth_m < 0)
    throw InputError(file, "laser.gap_min_depth_m", "must be >= 0");
  if (templates.empty()) throw InputError(file, "laser.templates", "needs at least one template");
  for (const auto& t : templates)
    for (const auto& l : t.legs)
      if (!std::isfinite(l.lateral_m) || !std::isfinite(l.depth_m) || l.depth_m < 0)
        throw InputError(file, "laser.templates." + t.name, "leg offsets must be finite, depth >= 0");
}

}  // namespace tagalong::laser
