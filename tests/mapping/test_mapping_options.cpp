#include <doctest/doctest.h>

#include "core/config.hpp"
#include "mapping/mapping_options.hpp"
#include "test_support.hpp"

using namespace tagalong;
using namespace tagalong::mapping;

TEST_CASE("configs/paper.yaml mapping section equals the built-in defaults, unknown keys are rejected") {
  const auto cfg = ConfigReader::load(std::string(TAGALONG_SOURCE_DIR) + "/configs/paper.yaml");
  const MappingOptions o = MappingOptions::from_yaml(cfg.child("mapping"));
  const MappingOptions d;
  CHECK(o.grid.resolution_m == d.grid.resolution_m);
  CHECK(o.grid.log_odds_hit == d.grid.log_odds_hit);
  CHECK(o.grid.log_odds_free == d.grid.log_odds_free);
  CHECK(o.grid.log_odds_min == d.grid.log_odds_min);
  CHECK(o.grid.log_odds_max == d.grid.log_odds_max);
  CHECK(o.grid.occupied_above == d.grid.occupied_above);
  CHECK(o.grid.free_below == d.grid.free_below);
  CHECK(o.grid.max_map_range_m == d.grid.max_map_range_m);
  CHECK(o.grid.max_range_clear_m == d.grid.max_range_clear_m);
  CHECK(o.grid.see_through_margin_m == d.grid.see_through_margin_m);
  CHECK(o.grid.min_see_through == d.grid.min_see_through);
  CHECK(o.grid.margin_m == d.grid.margin_m);
  CHECK(o.grid.grazing_keep_cells == d.grid.grazing_keep_cells);
  CHECK(o.fusion.enabled == d.fusion.enabled);
  CHECK(o.fusion.odometry_sigma_rel == d.fusion.odometry_sigma_rel);
  CHECK(o.fusion.odometry_sigma_floor_m == d.fusion.odometry_sigma_floor_m);
  CHECK(o.fusion.odometry_turn_sigma_rel == d.fusion.odometry_turn_sigma_rel);
  CHECK(o.fusion.odometry_heading_sigma_deg_per_m == d.fusion.odometry_heading_sigma_deg_per_m);
  CHECK(o.fusion.odometry_heading_sigma_floor_deg == d.fusion.odometry_heading_sigma_floor_deg);
  CHECK(o.fusion.match_information_scale == d.fusion.match_information_scale);
  CHECK(o.fusion.gate_chi2 == d.fusion.gate_chi2);
  CHECK(o.fusion.slide_sd_ratio == d.fusion.slide_sd_ratio);
  CHECK(o.fusion.max_slip_fraction == d.fusion.max_slip_fraction);
  CHECK(o.fusion.max_slip_floor_m == d.fusion.max_slip_floor_m);
  CHECK(o.icp.max_iterations == d.icp.max_iterations);
  CHECK(o.icp.max_corr_dist_start_m == d.icp.max_corr_dist_start_m);
  CHECK(o.icp.max_corr_dist_end_m == d.icp.max_corr_dist_end_m);
  CHECK(o.icp.gate_shrink == d.icp.gate_shrink);
  CHECK(o.icp.settle_trans_m == d.icp.settle_trans_m);
  CHECK(o.icp.settle_rot_rad == d.icp.settle_rot_rad);
  CHECK(o.icp.trim_fraction == d.icp.trim_fraction);
  CHECK(o.icp.trim_by_surface_distance == d.icp.trim_by_surface_distance);
  CHECK(o.icp.cauchy_min_m == d.icp.cauchy_min_m);
  CHECK(o.icp.cauchy_gate_share == d.icp.cauchy_gate_share);
  CHECK(o.icp.converge_trans_m == d.icp.converge_trans_m);
  CHECK(o.icp.converge_rot_rad == d.icp.converge_rot_rad);
  CHECK(o.icp.min_correspondences == d.icp.min_correspondences);
  CHECK(o.icp.min_inlier_fraction == d.icp.min_inlier_fraction);
  CHECK(o.icp.good_inlier_fraction == d.icp.good_inlier_fraction);
  CHECK(o.icp.hypothesis_rot_step_deg == d.icp.hypothesis_rot_step_deg);
  CHECK(o.icp.hypothesis_rot_count == d.icp.hypothesis_rot_count);
  CHECK(o.icp.degenerate_ratio == d.icp.degenerate_ratio);
  CHECK(o.pcl_icp.max_iterations == d.pcl_icp.max_iterations);
  CHECK(o.pcl_icp.max_corr_dist_m == d.pcl_icp.max_corr_dist_m);
  CHECK(o.pcl_icp.transformation_epsilon == d.pcl_icp.transformation_epsilon);
  CHECK(o.pcl_icp.fitness_epsilon == d.pcl_icp.fitness_epsilon);
  CHECK(o.points.max_range_m == d.points.max_range_m);
  CHECK(o.points.normal_half_window == d.points.normal_half_window);
  CHECK(o.points.normal_max_gap_m == d.points.normal_max_gap_m);
  CHECK(o.points.normal_max_flatness == d.points.normal_max_flatness);
  CHECK(o.odometry_jump_m == d.odometry_jump_m);
  CHECK(o.odometry_jump_deg == d.odometry_jump_deg);
  CHECK(o.max_correction_m == d.max_correction_m);
  CHECK(o.max_correction_base_m == d.max_correction_base_m);
  CHECK(o.max_correction_per_m == d.max_correction_per_m);
  CHECK(o.max_correction_deg == d.max_correction_deg);
  CHECK(o.keyframe_trans_m == d.keyframe_trans_m);
  CHECK(o.keyframe_rot_deg == d.keyframe_rot_deg);
  CHECK(o.keyframe_seed_score_margin == d.keyframe_seed_score_margin);
  CHECK(o.poor_match_seed_score_margin == d.poor_match_seed_score_margin);
  CHECK(o.degenerate_rematch_turn_deg == d.degenerate_rematch_turn_deg);
  CHECK(o.match_free_space_margin == d.match_free_space_margin);
  CHECK(o.revisit.min_path_m == d.revisit.min_path_m);
  CHECK(o.revisit.radius_m == d.revisit.radius_m);
  CHECK(o.revisit.max_correction_m == d.revisit.max_correction_m);
  CHECK(o.revisit.max_correction_deg == d.revisit.max_correction_deg);
  CHECK(o.revisit.min_inlier_fraction == d.revisit.min_inlier_fraction);
  CHECK(o.revisit.max_keyframes == d.revisit.max_keyframes);
  CHECK(o.revisit.gain == d.revisit.gain);
  CHECK(o.revisit.changed_margin_m == d.revisit.changed_margin_m);
  CHECK(o.weak_overlay_score == d.weak_overlay_score);
  CHECK(o.weak_overlay_max_correction_deg == d.weak_overlay_max_correction_deg);

  const ConfigReader bad(YAML::Load("{grid: {resolutoin_m: 0.1}}"), "x.yaml", "mapping");
  CHECK_THROWS_AS(MappingOptions::from_yaml(bad), InputError);
  const ConfigReader neg(YAML::Load("{grid: {resolution_m: -1}}"), "x.yaml", "mapping");
  CHECK_THROWS_AS(MappingOptions::from_yaml(neg), InputError);
}

TEST_CASE("every grid and score key the config accepts is read, not silently ignored") {
  const ConfigReader c(YAML::Load("{grid: {appear_free_log_odds: -2.5, appear_persist_scans: 4, followed_person_radius_m: 0.6},"
                                  " icp: {score_sigma_m: 0.1, score_resolution_m: 0.02, score_max_range_m: 8,"
                                  " hypothesis_by_score: false, degenerate_score_margin: 0.2}}"),
                       "x.yaml", "mapping");
  const MappingOptions o = MappingOptions::from_yaml(c);
  CHECK(o.grid.appear_free_log_odds == -2.5);
  CHECK(o.grid.appear_persist_scans == 4);
  CHECK(o.grid.followed_person_radius_m == 0.6);
  CHECK(o.icp.score.sigma_m == 0.1);
  CHECK(o.icp.score.resolution_m == 0.02);
  CHECK(o.icp.score.max_range_m == 8);
  CHECK(o.icp.hypothesis_by_score == false);
  CHECK(o.icp.degenerate_score_margin == 0.2);
  const ConfigReader kf(YAML::Load("{keyframe_trans_m: 0.4, keyframe_rot_deg: 5, keyframe_seed_score_margin: -1, poor_match_seed_score_margin: 0.2, degenerate_rematch_turn_deg: 3, match_free_space_margin: -1}"), "x.yaml", "mapping");
  const MappingOptions ok = MappingOptions::from_yaml(kf);
  CHECK(ok.keyframe_trans_m == 0.4);
  CHECK(ok.keyframe_rot_deg == 5);
  CHECK(ok.keyframe_seed_score_margin == -1);
  CHECK(ok.poor_match_seed_score_margin == 0.2);
  CHECK(ok.degenerate_rematch_turn_deg == 3);
  CHECK(ok.match_free_space_margin == -1);
  const ConfigReader rv(YAML::Load("{revisit: {min_path_m: 4, radius_m: 2, max_correction_m: 0.1, max_correction_deg: 0.5,"
                                   " min_inlier_fraction: 0.7, max_keyframes: 3, gain: 0.25, changed_margin_m: 0}}"), "x.yaml", "mapping");
  const MappingOptions orv = MappingOptions::from_yaml(rv);
  CHECK(orv.revisit.min_path_m == 4);
  CHECK(orv.revisit.radius_m == 2);
  CHECK(orv.revisit.max_correction_m == 0.1);
  CHECK(orv.revisit.max_correction_deg == 0.5);
  CHECK(orv.revisit.min_inlier_fraction == 0.7);
  CHECK(orv.revisit.max_keyframes == 3);
  CHECK(orv.revisit.gain == 0.25);
  CHECK(orv.revisit.changed_margin_m == 0);
  for (const char* bad : {"{revisit: {radius_m: 0}}", "{revisit: {max_keyframes: 0}}", "{revisit: {min_inlier_fraction: 1.5}}",
                          "{revisit: {max_correction_deg: -1}}", "{revisit: {radius: 2}}", "{revisit: {gain: 0}}",
                          "{revisit: {changed_margin_m: -0.1}}"})
    CHECK_THROWS_AS(MappingOptions::from_yaml(ConfigReader(YAML::Load(bad), "x.yaml", "mapping")), InputError);
  const ConfigReader kneg(YAML::Load("{keyframe_trans_m: -0.1}"), "x.yaml", "mapping");
  CHECK_THROWS_AS(MappingOptions::from_yaml(kneg), InputError);
  const ConfigReader zero(YAML::Load("{grid: {appear_persist_scans: 0}}"), "x.yaml", "mapping");
  CHECK_THROWS_AS(MappingOptions::from_yaml(zero), InputError);
}

TEST_CASE("every fusion key is read and validated") {
  const ConfigReader c(YAML::Load("{fusion: {enabled: false, odometry_sigma_rel: 0.05, odometry_sigma_floor_m: 0.001,"
                                  " odometry_turn_sigma_rel: 0.1, odometry_heading_sigma_deg_per_m: 1.5,"
                                  " odometry_heading_sigma_floor_deg: 0.5, match_information_scale: 0.7, gate_chi2: 9.2,"
                                  " slide_sd_ratio: 3.5}}"),
                       "x.yaml", "mapping");
  const MappingOptions o = MappingOptions::from_yaml(c);
  CHECK(o.fusion.enabled == false);
  CHECK(o.fusion.odometry_sigma_rel == 0.05);
  CHECK(o.fusion.odometry_sigma_floor_m == 0.001);
  CHECK(o.fusion.odometry_turn_sigma_rel == 0.1);
  CHECK(o.fusion.odometry_heading_sigma_deg_per_m == 1.5);
  CHECK(o.fusion.odometry_heading_sigma_floor_deg == 0.5);
  CHECK(o.fusion.match_information_scale == 0.7);
  CHECK(o.fusion.gate_chi2 == 9.2);
  CHECK(o.fusion.slide_sd_ratio == 3.5);
  CHECK(MappingOptions::from_yaml(ConfigReader(YAML::Load("{fusion: {slide_sd_ratio: 0}}"), "x.yaml", "mapping"))
            .fusion.slide_sd_ratio == 0);
  for (const char* bad : {"{fusion: {match_information_scale: 0}}", "{fusion: {odometry_sigma_floor_m: 0}}",
                          "{fusion: {odometry_sigma_rel: -0.1}}", "{fusion: {gate_chi2: -1}}",
                          "{fusion: {min_pairs: 30}}", "{fusion: {slide_sd_ratio: 0.5}}", "{fusion: {slide_sd_ratio: -1}}",
                          "{fusion: {max_slip_fraction: -0.1}}", "{fusion: {max_slip_floor_m: -0.01}}"})
    CHECK_THROWS_AS(MappingOptions::from_yaml(ConfigReader(YAML::Load(bad), "x.yaml", "mapping")), InputError);
}
