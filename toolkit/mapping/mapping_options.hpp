#pragma once
// All mapping parameters, read from the `mapping` section of a config
// (configs/paper.yaml). Defaults equal that file.
#include "core/config.hpp"
#include "mapping/log_odds_map.hpp"
#include "mapping/odometry_fusion.hpp"
#include "mapping/pcl_icp.hpp"
#include "mapping/plicp.hpp"
#include "mapping/scan_points.hpp"

namespace tagalong::mapping {

// Places passed before (the way back along the outward way, a loop): a
// new keyframe is also matched against a virtual scan of the old keyframes
// near it (trajectory_builder.cpp) and its pose taken from there, so that
// the two passes of a corridor draw one wall instead of two a drift apart.
// See paper.yaml for what it did; configs/radish.yaml turns it off.
struct RevisitOptions {
  double min_path_m = 5.0;       // old: at least this much driven since it (< 0: off)
  double radius_m = 3.0;         // ...and within this distance of the new keyframe
  double max_correction_m = 0.05;   // the match moves the new keyframe's pose by at most this...
  double max_correction_deg = 0.3;  // ...and this (the drift between passes, not a relocalisation)
  double min_inlier_fraction = 0.6;  // the match against it at least this good
  int max_keyframes = 6;             // the nearest this many old keyframes make the virtual scan
  double gain = 0.5;                 // share of the match's correction taken (its noise is about the drift's size)
  // Points of either view lying this far inside space the other side's
  // laser saw through (mapping/free_space_violations.hpp) changed between
  // the passes and are left out of the match; 0: none.
  double changed_margin_m = 0.15;
};

struct MappingOptions {
  ScanPointsOptions points;
  PlIcpOptions icp;
  PclIcpOptions pcl_icp;
  OccupancyOptions grid;
  FusionOptions fusion;  // our ICP's match fused with trusted odometry
  RevisitOptions revisit;
  // An odometry increment beyond either bound between two scans is a jump
  // (wrap-around, reset, bad record): warned and not trusted as a seed.
  double odometry_jump_m = 3.0;
  double odometry_jump_deg = 90.0;
  // ICP results that differ from the odometry increment by more than this are
  // rejected (the match locked onto the wrong structure): odometry is kept.
  double max_correction_m = 1.0;
  // ...and the translation bound is tighter for short steps: at most
  // max_correction_base_m + max_correction_per_m x the odometry's motion
  // (seed) length. Wheels turning in place do not err by 0.3 m (fhw 60, 62:
  // a spin, the match slid 0.30 and 0.45 m and turned 8-16 deg wrong).
  double max_correction_base_m = 0.3;
  double max_correction_per_m = 0.3;
  double max_correction_deg = 30.0;
  // ...except that a rotation beyond max_correction_deg is kept when our ICP
  // matched strongly (RMS residual at most this and at least this share of
  // inliers): odometry itself can miss a turn, and a wrong lock leaves a
  // large residual. The translation bound always holds (a corridor slide can
  // fit well).
  double strong_match_residual_m = 0.02;
  double strong_match_inlier_fraction = 0.5;
  // A match (not strong) turning trusted odometry by more than
  // weak_overlay_max_correction_deg is rejected when the scans overlay
  // (mapping/scan_score.hpp) below weak_overlay_score there; 0: never.
  double weak_overlay_score = 0.25;
  double weak_overlay_max_correction_deg = 10.0;
  // A scan starts a new keyframe (the reference the next scans are matched
  // against) once the robot has moved this far or turned this much from the
  // last one (or its match failed); 0 and 0: every scan is one (scan to
  // previous scan). See trajectory_builder.cpp for the measurement.
  double keyframe_trans_m = 0.7;
  double keyframe_rot_deg = 10.0;
  // A match against an older keyframe is rejected (the step goes on
  // odometry) when the scans overlay (mapping/scan_score.hpp) this much
  // better at its seed; negative: never.
  double keyframe_seed_score_margin = 0.05;
  // A poor match of the previous scan (PLICP's first try below
  // icp.good_inlier_fraction, rotation hypotheses compared) is rejected
  // when trusted odometry overlays the scans more than this better than it
  // (scores lie in [0, 1]: above 1 never, below -1 always).
  double poor_match_seed_score_margin = 0.0;
  // A degenerate match of the previous scan that turns trusted odometry by
  // at least this much is matched again from turned_odometry_seed()
  // (trajectory_builder.hpp): its unseen direction came from a translation
  // integrated along the wrong heading. 0: never.
  double degenerate_rematch_turn_deg = 8.0;
  // A match is rejected (the step stays on trusted odometry) when it lays
  // more than this many more points of the two scans in each other's
  // seen-free space (mapping/free_space_violations.hpp) than the odometry
  // seed does; negative: never.
  double match_free_space_margin = 10;

  // `section` is the `mapping` section (ConfigReader::child("mapping")).
  static MappingOptions from_yaml(const ConfigReader& section);
};

}  // namespace tagalong::mapping
