#pragma once
// Options of the three-cue tracker; defaults equal configs/paper.yaml
// sections `laser` and `tracking`.
#include <cstdint>
#include <string>

#include "core/config.hpp"
#include "laser/laser_options.hpp"
#include "tracking/cue_set.hpp"
#include "tracking/fusion.hpp"
#include "tracking/particle_filter.hpp"
#include "tracking/person_region.hpp"

namespace tagalong::tracking {

struct TrackerOptions {
  laser::LaserOptions laser;
  PersonRegionOptions region;
  ParticleFilterOptions pf;
  CueSet cues;                      // L+H+C
  double d_a_mm = 50.0;             // Eq. 10-12 neighbourhood (paper, section 6.2)
  // Eq. 17's component: "agreement" (ours) or "first" (as printed); see
  // tracking/fusion.hpp.
  FusionAxis fusion_axis = FusionAxis::kAgreement;
  FusionStats fusion_stats = FusionStats::kAll;  // Eq. 13-16 over every point (kObserved: tried, did not pay)
  FusionScale fusion_scale = FusionScale::kMoments;  // Eq. 13-15 as printed (kRanks: normal scores first)
  // Which representative points get V: "near" = within eval_radius_m of the
  // predicted particle centroid (the paper evaluates only points close to
  // particles), "all" = every point (for the Table 1 measure and the figures).
  std::string eval_scope = "near";
  double eval_radius_m = 1.0;
  // Colour histograms (C) from at most about this many pixels per box, on a
  // regular grid (0 = every pixel); the target's model uses every pixel.
  // Speed; our choice; tests bound the change of C against every pixel.
  int color_samples = 800;
  // Neighbouring points of one person give nearly the same box: boxes are
  // snapped to a grid of 1/hog_snap of their height and scored once per frame,
  // for H and for C (0 = no snapping). Our choice, for speed.
  int hog_snap = 24;
  // The HOG window spans the person's height times this, about the person
  // box's centre: the Daimler crops (18x36) show the pedestrian over rows
  // ~5.5-33 of 36 (mean gradient profile of set 1), i.e. with a margin of
  // 36 / 27.5 = 1.3. 1.0 = the bare person box.
  double hog_box_scale = 1.3;
  // H counts at a point only if at least this share of the person's HOG
  // window (hog_window of the unclipped person box) is inside the image;
  // elsewhere H is unavailable (see configs/paper.yaml). 0 = wherever the
  // person region counts (person.min_visible), as before session 6.
  double hog_min_visible = 0.75;
  double hog_box_raise = 0.1;  // HOG window moved up by this share of its height (see configs/paper.yaml)
  // The H and C regions of a point are those of a person standing at the
  // centroid of the points within this radius (tracking/person_region.hpp):
  // a representative point lies on one leg, about W/2 = 0.25 m from the
  // person's middle, and the classifier scores a box shifted by that much
  // far lower (tagalong hog-check). 0 = at the point, as the paper (the
  // default: on the simulator's suite, with hog_shifts 1, 0.25 / 0.4 m moved
  // the AUC of H at the target's points from 0.553 to 0.552 / 0.590 only).
  double region_centre_radius_m = 0.0;
  // H is the largest over the box and the boxes hog_shifts snap cells to
  // either side (tracking/hog_cue.hpp). 0 = the box alone (default; 1 raised
  // the AUC of H at the target's points from 0.535 to 0.552 only).
  int hog_shifts = 0;
  // How the HOG cue reads a box: "fast", "resize" (the reference) or
  // "pyramid"; see tracking/region_scorer.hpp.
  std::string hog_path = "fast";
  // Lost target: support (largest unnormalised particle weight, Eq. 4) below
  // lost_support_min for lost_frames frames in a row.
  double lost_support_min = 0.05;
  int lost_frames = 3;
  // Re-acquisition: the point with the best colour match, if at least this.
  double reacquire_min_c = 0.5;
  std::uint64_t seed = 1;

  // Reads the `laser` and `tracking` sections of a whole config.
  static TrackerOptions from_yaml(const ConfigReader& root);
};

}  // namespace tagalong::tracking
