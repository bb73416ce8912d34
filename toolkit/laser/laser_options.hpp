#pragma once
// Options of the laser module (paper section 3.1-3.2): the leg gap W of
// Eq. 1-2 and 7, T_max of Eq. 5, and the seven leg templates, all metric.
// Defaults equal configs/paper.yaml section `laser`.
#include <string>
#include <vector>

#include "core/config.hpp"

namespace tagalong::laser {

// One leg of a template: its centre's lateral offset from the template centre
// (m, +left as seen from the sensor) and how far its front surface lies behind
// the nearest leg's front surface (m, >= 0).
struct TemplateLeg {
  double lateral_m = 0;
  double depth_m = 0;
};

struct LegTemplate {
  std::string name;
  std::vector<TemplateLeg> legs;
};

struct LaserOptions {
  // W: expected length between legs (m). The paper gives no value; 0.5 m is
  // our choice so that the template window of Eq. 7 (+-W/2 about the person
  // centre) spans both legs of an open stance.
  double leg_gap_m = 0.5;
  // T_max (mm): range differences D - U are clipped to +-T_max (paper: 700 mm).
  double t_max_mm = 700.0;
  // A window beam where the template has no leg (its value T_max) costs
  // max(0, background_mm - (D - U)): a return at least this far behind U is
  // as good as empty, one nearer costs the shortfall. 0 (default) = t_max_mm:
  // Eq. 5-6 as printed (|D - U - T_max| with D - U clipped to [0, T_max]);
  // see configs/paper.yaml. At most t_max_mm.
  double background_mm = 0.0;
  // Leg cross-section radius (m) used to draw the templates (our choice: 0.06).
  double leg_radius_m = 0.06;
  // Eq. 1 fills a beam only when nearer returns lie on both sides of it within
  // the window, each nearer by at least this (m); our reading of the paper's
  // condition D(theta+l+k) < D(theta+l), with a margin against range noise.
  double gap_min_depth_m = 0.1;
  // Templates are sampled per distance in bins of this width (m).
  double sample_bin_m = 0.01;
  // Eq. 5 as printed, L = 2 A T_max - S, grows with A and so with nearness:
  // a wall beside the robot outscores a person a metre further on. With
  // per_beam_score, L is divided by 2A + 1 (the window's beams), the mean
  // per-beam agreement, comparable across distances (our choice; false = the
  // printed form).
  bool per_beam_score = true;
  std::vector<LegTemplate> templates = default_templates();

  static std::vector<LegTemplate> default_templates();
  static LaserOptions from_yaml(const ConfigReader& c);
  void validate(const std::string& file) const;
};

}  // namespace tagalong::laser
