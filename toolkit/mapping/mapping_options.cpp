#include "mapping/mapping_options.hpp"

#include <cmath>

namespace tagalong::mapping {

MappingOptions MappingOptions::from_yaml(const ConfigReader& c) {
  MappingOptions o;
  c.allow_only({"points", "icp", "pcl_icp", "grid", "odometry_jump_m", "odometry_jump_deg", "fusion", "revisit", "max_correction_m", "max_correction_base_m", "max_correction_per_m",
                "max_correction_deg", "strong_match_residual_m", "strong_match_inlier_fraction", "keyframe_trans_m", "keyframe_rot_deg", "keyframe_seed_score_margin", "poor_match_seed_score_margin", "degenerate_rematch_turn_deg", "match_free_space_margin", "weak_overlay_score", "weak_overlay_max_correction_deg"});
  c.get("odometry_jump_m", o.odometry_jump_m);
  c.get("odometry_jump_deg", o.odometry_jump_deg);
  c.get("max_correction_m", o.max_correction_m);
  c.get("max_correction_base_m", o.max_correction_base_m);
  c.get("max_correction_per_m", o.max_correction_per_m);
  if (!(o.max_correction_base_m >= 0)) c.fail("max_correction_base_m", "must be non-negative");
  if (!(o.max_correction_per_m >= 0)) c.fail("max_correction_per_m", "must be non-negative");
  c.get("max_correction_deg", o.max_correction_deg);
  c.get("strong_match_residual_m", o.strong_match_residual_m);
  c.get("strong_match_inlier_fraction", o.strong_match_inlier_fraction);
  c.get("keyframe_trans_m", o.keyframe_trans_m);
  c.get("keyframe_rot_deg", o.keyframe_rot_deg);
  c.get("keyframe_seed_score_margin", o.keyframe_seed_score_margin);
  c.get("poor_match_seed_score_margin", o.poor_match_seed_score_margin);
  c.get("degenerate_rematch_turn_deg", o.degenerate_rematch_turn_deg);
  c.get("match_free_space_margin", o.match_free_space_margin);
  if (std::isnan(o.match_free_space_margin)) c.fail("match_free_space_margin", "must be a number (negative: off)");
  if (!(o.degenerate_rematch_turn_deg >= 0)) c.fail("degenerate_rematch_turn_deg", "must be non-negative");
  if (!std::isfinite(o.poor_match_seed_score_margin)) c.fail("poor_match_seed_score_margin", "must be a number");
  c.get("weak_overlay_score", o.weak_overlay_score);
  c.get("weak_overlay_max_correction_deg", o.weak_overlay_max_correction_deg);
  if (!(o.weak_overlay_max_correction_deg >= 0)) c.fail("weak_overlay_max_correction_deg", "must be at least 0");
  if (!(o.keyframe_trans_m >= 0)) c.fail("keyframe_trans_m", "must be at least 0");
  if (!(o.keyframe_rot_deg >= 0)) c.fail("keyframe_rot_deg", "must be at least 0");
  const ConfigReader p = c.child("points");
  p.allow_only({"max_range_m", "normal_half_window", "normal_max_gap_m", "normal_max_flatness"});
  p.get("max_range_m", o.points.max_range_m);
  p.get("normal_half_window", o.points.normal_half_window);
  p.get("normal_max_gap_m", o.points.normal_max_gap_m);
  p.get("normal_max_flatness", o.points.normal_max_flatness);
  const ConfigReader i = c.child("icp");
  i.allow_only({"max_iterations", "max_corr_dist_start_m", "max_corr_dist_end_m", "gate_shrink", "settle_trans_m", "settle_rot_rad", "trim_fraction", "trim_by_surface_distance",
                "cauchy_min_m", "cauchy_gate_share", "converge_trans_m", "converge_rot_rad", "min_correspondences",
                "min_inlier_fraction", "good_inlier_fraction", "hypothesis_rot_step_deg", "hypothesis_rot_count",
                "hypothesis_early_stop",
                "degenerate_ratio", "score_sigma_m", "score_resolution_m", "score_max_range_m",
                "hypothesis_by_score", "degenerate_score_margin"});
  i.get("max_iterations", o.icp.max_iterations);
  i.get("max_corr_dist_start_m", o.icp.max_corr_dist_start_m);
  i.get("max_corr_dist_end_m", o.icp.max_corr_dist_end_m);
  i.get("gate_shrink", o.icp.gate_shrink);
  i.get("settle_trans_m", o.icp.settle_trans_m);
  i.get("settle_rot_rad", o.icp.settle_rot_rad);
  i.get("trim_fraction", o.icp.trim_fraction);
  i.get("trim_by_surface_distance", o.icp.trim_by_surface_distance);
  i.get("cauchy_min_m", o.icp.cauchy_min_m);
  i.get("cauchy_gate_share", o.icp.cauchy_gate_share);
  i.get("converge_trans_m", o.icp.converge_trans_m);
  i.get("converge_rot_rad", o.icp.converge_rot_rad);
  i.get("min_correspondences", o.icp.min_correspondences);
  i.get("min_inlier_fraction", o.icp.min_inlier_fraction);
  i.get("good_inlier_fraction", o.icp.good_inlier_fraction);
  i.get("hypothesis_rot_step_deg", o.icp.hypothesis_rot_step_deg);
  i.get("hypothesis_rot_count", o.icp.hypothesis_rot_count);
  i.get("hypothesis_early_stop", o.icp.hypothesis_early_stop);
  i.get("degenerate_ratio", o.icp.degenerate_ratio);
  i.get("score_sigma_m", o.icp.score.sigma_m);
  i.get("score_resolution_m", o.icp.score.resolution_m);
  i.get("score_max_range_m", o.icp.score.max_range_m);
  i.get("hypothesis_by_score", o.icp.hypothesis_by_score);
  i.get("degenerate_score_margin", o.icp.degenerate_score_margin);
  if (!(o.icp.score.sigma_m > 0) || !(o.icp.score.resolution_m > 0)) i.fail("score_sigma_m", "score sigma and resolution must be positive");
  if (!(o.icp.gate_shrink > 0 && o.icp.gate_shrink <= 1)) i.fail("gate_shrink", "must be in (0, 1]");
  if (!(o.icp.trim_fraction >= 0 && o.icp.trim_fraction < 1)) i.fail("trim_fraction", "must be in [0, 1)");
  if (o.icp.max_iterations < 1) i.fail("max_iterations", "must be at least 1");
  const ConfigReader b = c.child("pcl_icp");
  b.allow_only({"max_iterations", "max_corr_dist_m", "transformation_epsilon", "fitness_epsilon"});
  b.get("max_iterations", o.pcl_icp.max_iterations);
  b.get("max_corr_dist_m", o.pcl_icp.max_corr_dist_m);
  b.get("transformation_epsilon", o.pcl_icp.transformation_epsilon);
  b.get("fitness_epsilon", o.pcl_icp.fitness_epsilon);
  const ConfigReader f = c.child("fusion");
  f.allow_only({"enabled", "odometry_sigma_rel", "odometry_sigma_floor_m", "odometry_turn_sigma_rel",
                "odometry_heading_sigma_deg_per_m", "odometry_heading_sigma_floor_deg", "match_information_scale",
                "gate_chi2", "slide_sd_ratio", "max_slip_fraction", "max_slip_floor_m"});
  f.get("enabled", o.fusion.enabled);
  f.get("odometry_sigma_rel", o.fusion.odometry_sigma_rel);
  f.get("odometry_sigma_floor_m", o.fusion.odometry_sigma_floor_m);
  f.get("odometry_turn_sigma_rel", o.fusion.odometry_turn_sigma_rel);
  f.get("odometry_heading_sigma_deg_per_m", o.fusion.odometry_heading_sigma_deg_per_m);
  f.get("odometry_heading_sigma_floor_deg", o.fusion.odometry_heading_sigma_floor_deg);
  f.get("match_information_scale", o.fusion.match_information_scale);
  f.get("gate_chi2", o.fusion.gate_chi2);
  f.get("slide_sd_ratio", o.fusion.slide_sd_ratio);
  f.get("max_slip_fraction", o.fusion.max_slip_fraction);
  f.get("max_slip_floor_m", o.fusion.max_slip_floor_m);
  if (!(o.fusion.max_slip_fraction >= 0)) f.fail("max_slip_fraction", "must be non-negative (0: off)");
  if (!(o.fusion.max_slip_floor_m >= 0)) f.fail("max_slip_floor_m", "must be non-negative");
  for (const char* k : {"odometry_sigma_rel", "odometry_turn_sigma_rel", "odometry_heading_sigma_deg_per_m"}) {
    double v = 0;
    f.get(k, v);
    if (!(v >= 0)) f.fail(k, "must be non-negative");
  }
  // A zero floor would make a standing robot's odometry exact (a singular prior).
  if (!(o.fusion.odometry_sigma_floor_m > 0)) f.fail("odometry_sigma_floor_m", "must be positive");
  if (!(o.fusion.odometry_heading_sigma_floor_deg > 0)) f.fail("odometry_heading_sigma_floor_deg", "must be positive");
  if (!(o.fusion.match_information_scale > 0)) f.fail("match_information_scale", "must be positive");
  if (!(o.fusion.gate_chi2 > 0)) f.fail("gate_chi2", "must be positive");
  // Below 1 every match would count as weaker one way than the other.
  if (!(o.fusion.slide_sd_ratio == 0 || o.fusion.slide_sd_ratio >= 1))
    f.fail("slide_sd_ratio", "must be 0 (off) or at least 1");
  const ConfigReader rv = c.child("revisit");
  rv.allow_only({"min_path_m", "radius_m", "max_correction_m", "max_correction_deg", "min_inlier_fraction", "max_keyframes", "gain",
                 "changed_margin_m"});
  rv.get("gain", o.revisit.gain);
  if (!(o.revisit.gain > 0 && o.revisit.gain <= 1)) rv.fail("gain", "must be in (0, 1]");
  rv.get("max_keyframes", o.revisit.max_keyframes);
  if (o.revisit.max_keyframes < 1) rv.fail("max_keyframes", "must be at least 1");
  rv.get("min_path_m", o.revisit.min_path_m);
  rv.get("radius_m", o.revisit.radius_m);
  rv.get("max_correction_m", o.revisit.max_correction_m);
  rv.get("max_correction_deg", o.revisit.max_correction_deg);
  rv.get("min_inlier_fraction", o.revisit.min_inlier_fraction);
  rv.get("changed_margin_m", o.revisit.changed_margin_m);
  if (!(o.revisit.changed_margin_m >= 0)) rv.fail("changed_margin_m", "must be non-negative (0: off)");
  if (std::isnan(o.revisit.min_path_m)) rv.fail("min_path_m", "must be a number (negative: off)");
  if (!(o.revisit.radius_m > 0)) rv.fail("radius_m", "must be positive");
  if (!(o.revisit.max_correction_m > 0)) rv.fail("max_correction_m", "must be positive");
  if (!(o.revisit.max_correction_deg > 0)) rv.fail("max_correction_deg", "must be positive");
  if (!(o.revisit.min_inlier_fraction >= 0 && o.revisit.min_inlier_fraction <= 1))
    rv.fail("min_inlier_fraction", "must be in [0, 1]");
  const ConfigReader g = c.child("grid");
  g.allow_only({"resolution_m", "log_odds_hit", "log_odds_free", "log_odds_min", "log_odds_max", "occupied_above",
                "free_below", "max_map_range_m", "max_range_clear_m", "see_through_margin_m", "min_see_through",
                "followed_person_radius_m", "appear_free_log_odds", "appear_persist_scans", "grazing_keep_cells",
                "margin_m"});
  g.get("resolution_m", o.grid.resolution_m);
  g.get("log_odds_hit", o.grid.log_odds_hit);
  g.get("log_odds_free", o.grid.log_odds_free);
  g.get("log_odds_min", o.grid.log_odds_min);
  g.get("log_odds_max", o.grid.log_odds_max);
  g.get("occupied_above", o.grid.occupied_above);
  g.get("free_below", o.grid.free_below);
  g.get("max_map_range_m", o.grid.max_map_range_m);
  g.get("max_range_clear_m", o.grid.max_range_clear_m);
  g.get("see_through_margin_m", o.grid.see_through_margin_m);
  g.get("min_see_through", o.grid.min_see_through);
  g.get("followed_person_radius_m", o.grid.followed_person_radius_m);
  g.get("appear_free_log_odds", o.grid.appear_free_log_odds);
  g.get("appear_persist_scans", o.grid.appear_persist_scans);
  g.get("grazing_keep_cells", o.grid.grazing_keep_cells);
  if (!(o.grid.grazing_keep_cells >= 0)) g.fail("grazing_keep_cells", "must be non-negative");
  if (o.grid.appear_persist_scans < 1) g.fail("appear_persist_scans", "must be at least 1");
  g.get("margin_m", o.grid.margin_m);
  if (!(o.grid.resolution_m > 0)) g.fail("resolution_m", "must be positive");
  return o;
}

}  // namespace tagalong::mapping
