# The seed paper's parameters (000_a1e811d0c5e5dde4.txt). Every options
# struct in the code has these values as its defaults; a test checks that
# loading this file changes nothing. Where the paper is vague, the choice is
# ours and the comment says so. Each module owns one top-level section.

# --- vision: HOG and the boosted classifier (section 3.3) ---
# The paper names HOG + Real AdaBoost trained on Daimler but gives no layout;
# ours is the issue's OpenCV reference on the 18x36 crops (6x6 blocks of 3x3
# cells, stride 3, L2-Hys clip 0.2) with 18 signed bins -> 3,960 dimensions.
# Measured on Daimler T1 (boost as below, 500 weak): 9 unsigned bins 0.132,
# 18 signed 0.104; block stride 2 (4,032 dims, unsigned) 0.133: the contrast
# sign is what helps on these small grey crops, finer grids do not.
hog:
  window: [18, 36]
  block: [6, 6]
  block_stride: [3, 3]
  cell: [3, 3]
  bins: 18               # signed: 20 degrees per bin, as the unsigned 9
  l2hys_clip: 0.2
  win_sigma: -1          # <= 0: (block_w + block_h) / 8, as cv::HOGDescriptor
  gamma_correction: false
  signed_gradient: true  # 0..360 deg (T1 EER 0.132 -> 0.104, see above)
# Real AdaBoost (Schapire & Singer) with domain-partitioning weak learners
# (Eq. 8, H = sum of h). Not given by the paper: the weak learners' domain,
# bins, eps, weights, regularisation. T1 equal error rates below: train sets
# 1+2+3, test T1, this HOG layout (3,960 dims), at 500 / 1,000 weak learners of
# one run; linear SVM on the same features: 0.0915.
boost:
  weak: 500            # D, weak learners (the issue's figure; the EER figure uses the same count)
  bins: 16             # B quantiser bins per dimension, equal width over the training range
                       # (9 unsigned bins, single learners: 16 -> 0.147; 32: 0.151, 64: 0.162)
  eps: -1              # <= 0: 1 / number of training samples
  balanced_init: true  # initial weights: half the mass on each class
  # Weak learners on pairs of dimensions (Mita et al., "Joint Haar-like
  # features", ICCV 2005): the first dimension by the single-dimension search,
  # then its best partner over all dimensions, one output per joint cell.
  #   single, smoothing 0.3:                0.1044 / 0.1010 (session-2 default)
  #   joint 8 x 8, smoothing 0.3:           0.0965 / 0.0930
  #   joint 16 x 16, smoothing 0.3:         0.0913 / 0.0867
  #   joint 16 x 16, 200 candidates, 0.3:   0.0940 / 0.0890 (partner search 20x cheaper)
  #   joint 16 x 16, smoothing 0.5:         0.0860 / 0.0806
  #   joint 16 x 16, smoothing 0.7:         0.0892 / 0.0831
  #   joint 16 x 16, smoothing 0.5, partners among the best K single dimensions of the round:
  #     K = 100: 0.0921, 300: 0.0898, 1000: 0.0850 (default: no worse than all partners; 500 rounds
  #     took 1.4x the wall time of single learners back to back, all partners ~1.8x a round)
  #   same run, `bench-classifier` without --no-svm: 0.0850 vs linear SVM 0.0915
  weak_kind: joint     # single | joint
  joint_bins: 16       # J: joint domain J x J (each code coarsened to J bins; J <= bins, <= 16)
  joint_candidates: 1000  # partners searched: 0 = all dimensions, K = the K best single dimensions of the round
  # Regularisation (ours; unregularised boosting reaches zero training error by
  # round ~500 and T1 EER stays at 0.144-0.147 up to 2,000 rounds, 9 unsigned bins):
  shrinkage: 0.5       # learning rate: outputs scaled by 0.5 (single: 0.3 alone: T1 EER 0.147 -> 0.137 at 500)
  smoothing: 0.5       # bin weights blended with their neighbours' (joint: along each axis in turn); single
                       # learners: 0.3 alone 0.134 at 500, with shrinkage 0.132 (9 unsigned bins); joint: see above
  range_quantile: 0    # bin range from min / max (0.01 quantiles: 0.150 vs 0.147 at 500, no gain)
# Jittered copies of the training crops (ours; the paper trains on the Daimler
# crops as they are). The tracker scores the box of a representative point: on
# the simulator suite that box is off the person by |dx| 0.11 (median) / 0.24
# (p90) window widths and scaled 0.95-1.10 (hog-check boxes vs truth boxes),
# while every Daimler positive is centred. Measured (sets 1-3, 200 weak, suite
# of 14 logs; T1 EER / hog-check AUC truth box / target's points / Table 1 H, L+H+C):
#   off (default):                          0.097 / 0.739 / 0.572 / 0.396, 0.821
#   1 copy of each pedestrian, replicate:   0.120 / 0.658 / 0.550 (the copies' flat margin is learnt as "person")*
#   1 copy of each crop, replicate:         0.100 / 0.697 / 0.581*
#   1 copy of each crop, reflect:           0.105 / 0.705 / 0.620 / 0.349, 0.815
#   2 copies of each crop, reflect:         0.102 / 0.712 / 0.655*
#   (shift_x 0.2 throughout; * = before a fix of mirrored copies, which had flipped some originals too)
#   (no jitter) train --mirror:             0.0996 / 0.752 / 0.573 / 0.400, 0.820
#   (no jitter) --bootstrap-frames:         0.0912 / 0.737 / 0.453
# So jitter raises H at the target's own points but lowers it at the centred
# person, and Table 1 takes the best point of a frame: the target's best box
# beats the frame's best background box in 45 % of frames with or without
# jitter (46 % reflect, 52 % --mirror). Off by default.
jitter:
  positive_copies: 0   # jittered copies added per pedestrian (0: off)
  negative_copies: 0   # per non-pedestrian, same geometry: margins and resampling alike in both classes
  shift_x: 0.15        # horizontal shift uniform in +-0.15 window widths
  shift_y: 0.0         # vertical shift uniform in +- this many window heights
  scale: 0.05          # scale log-uniform in [1/1.05, 1.05] about the centre
  mirror: true         # each copy mirrored left-right with probability 1/2
  border: replicate    # margin the shift uncovers: replicate | reflect
  seed: 1              # copy k of crop i: derive_seed(seed, i, k)

# --- laser: representative points and leg templates (section 3.2) ---
laser:
  leg_gap_m: 0.5        # W of Eq. 1-2, 7; the paper gives no value (our choice, spans an open stance)
  t_max_mm: 700         # T_max of Eq. 5 (paper, section 6.2); the differences D - U are read clipped to [0, T_max]
                        # (a nearer beam costs T_max, not 2 T_max: legs-eval point AUC of L 0.486 -> 0.591)
  # A window beam where the template has no leg costs max(0, background_mm - (D - U)); 0 = T_max, Eq. 5-6 as
  # printed. Session 6 (behind real legs there is clutter within T_max): legs-eval point AUC of L on
  # ../shared/data/legs/labelled by background_mm: 700 (= 0) 0.591, 400 0.656, 300 0.667, 200 0.636, 100 0.561;
  # but on the simulator's suites (clean backgrounds, walls gain as much) at 300 Table 1 L 0.645 -> 0.472
  # (seed 1), 0.655 -> 0.455 (seed 2), L+H+C 0.915 -> 0.911, 0.928 -> 0.919 (at hog_min_visible 0.7): so as printed.
  background_mm: 0
  leg_radius_m: 0.06    # leg cross-section used to draw the templates (our choice)
  gap_min_depth_m: 0.1  # Eq. 1 fills a beam only if both sides are nearer by this (our reading, noise margin)
  sample_bin_m: 0.01    # templates sampled per distance in 1 cm bins (A depends on U, Eq. 7)
  per_beam_score: true  # L of Eq. 5 divided by the 2A+1 beams: as printed it grows with nearness (our choice)
  # The seven stances of ref. [5] (Fig. 6) as we read them: legs as
  # [lateral_m (+left), depth_m behind the nearest leg's front].
  templates:
    - {name: closed,        legs: [[0.06, 0.0], [-0.06, 0.0]]}
    - {name: open,          legs: [[0.15, 0.0], [-0.15, 0.0]]}
    - {name: left_forward,  legs: [[0.10, 0.0], [-0.10, 0.15]]}
    - {name: right_forward, legs: [[0.10, 0.15], [-0.10, 0.0]]}
    - {name: left_stride,   legs: [[0.12, 0.0], [-0.12, 0.30]]}
    - {name: right_stride,  legs: [[0.12, 0.30], [-0.12, 0.0]]}
    - {name: single,        legs: [[0.0, 0.0]]}

# --- tracking: cues, fusion, particle filter (sections 3.1, 3.4, 3.5) ---
tracking:
  cues: L+H+C           # the integrated value of section 3.5; ablations set a subset
  d_a_mm: 50            # Eq. 10-12 neighbourhood (paper, section 6.2)
  fusion_axis: agreement  # Eq. 17 reads the principal component of the cues' agreement (largest share of the cue sum's variance, = the first component unless that is a contrast between cues); "first" = the largest-eigenvalue component as printed (our reading: its sign is arbitrary when cues disagree)
  fusion_stats: all     # Eq. 13-16 statistics over every point, stand-ins for H and C outside the camera included (as sessions 1-3); "observed" = only the points every cue measured (session 4: simulator suite Table 1 of L+H+C 0.821 -> 0.777, so not used)
  fusion_scale: moments  # Eq. 13-15 as printed (mean and deviation); "ranks" = normal scores of each cue first, so no cue's long tail (H) decides alone (session 4, simulator suite: L+H+C 0.825 -> 0.813, look-alike family 0.640 -> 0.842 but return_obstacle 0.901 -> 0.722, so not used)
  eval_scope: near      # V only at points near the particles (section 3.1); "all" for figures / Table 1
  eval_radius_m: 1.0    # "near" = within this of the predicted particle centroid (our choice)
  color_samples: 800    # C from ~800 grid-sampled pixels per box, 0 = every pixel (speed; our choice; C within 0.05 of every pixel, tested)
  hog_snap: 24          # H/C boxes snapped to 1/24 of their height and scored once per frame (speed; our choice)
  region_centre_radius_m: 0  # > 0: H and C regions centred on the centroid of the points within this radius (the person's middle, not the leg); 0 = at the point, as the paper (0.25-0.4 gained little, tagalong hog-check)
  hog_shifts: 0         # > 0: H = max over the box and the boxes this many snap cells left and right (the classifier is position-sensitive); 0 = the box alone (1 gained little)
  hog_box_scale: 1.3    # HOG window = person height x 1.3 about its centre: Daimler crops show the person over rows ~5.5-33 of 36 (our measurement)
  # HOG window raised by this share of its height: the projected person sits 0.04 H above the window's
  # centre, Daimler positives 0.035 H below it (session 4, measured). tagalong hog-check on the 14-log
  # suite (AUC truth box / target's points / other people) by raise: 0: 0.725/0.565/0.649,
  # 0.04: 0.847/0.735/0.683, 0.07: 0.887/0.811/0.701, 0.1: 0.930/0.881/0.718, 0.13: 0.931/0.896/0.638;
  # 0.1 (best on other people, within 0.001 of the best truth box). Table 1 H 0.378 -> 0.751.
  hog_box_raise: 0.1
  # H counts at a point only where this share of the person's HOG window (hog_window of the unclipped
  # person box) is inside the image; elsewhere H is no evidence either way (left out of Eq. 10-16, reads 0 in
  # Eq. 17), not the lowest value as outside the camera. 0 = H wherever the region counts. Session 6, the
  # 14-log suites (tagalong track --all-points dumps): the target's median H by that share: 0.5-0.6 -1.02,
  # 0.6-0.7 -0.84, 0.7-0.8 +0.86 (seed 1; seed 2 -2.32 / -0.11 / +0.13): below 0.7 (a target nearer than
  # ~1.5 m, head out of view) the classifier reads no person. Table 1 L+H+C seed 1 / seed 2 (C 0.892 / 0.930):
  # 0: 0.886 / 0.894; 0.65: 0.910 / 0.919; 0.7: 0.915 / 0.928; 0.75: 0.903 / 0.934; 0.8: 0.837 / 0.838.
  # 0.75, the one value above C on both; seed 3 (C 0.919): 0 0.944, 0.7 0.938, 0.75 0.926.
  hog_min_visible: 0.75
  hog_path: fast        # H: box area-averaged to the window, only the model's blocks (fast | resize | pyramid)
  lost_support_min: 0.05  # lost when the best particle weight exp(-D^2/2s^2) V stays below this ...
  lost_frames: 3          # ... for this many frames (our choice)
  reacquire_min_c: 0.5    # re-acquire at the best colour match if its Bhattacharyya >= this (our choice)
  seed: 1
  person:               # the image region of a person standing at R (sections 3.3-3.4)
    height_m: 1.7       # our choice: an average adult
    width_m: 0.5
    min_height_px: 24
    min_visible: 0.5
  particle_filter:
    particles: 300
    sigma_mm: 50        # sigma of Eq. 4 (paper), used as a standard deviation: exp(-D^2 / 2 sigma^2)
    init_spread_m: 0.1  # noise of the initial particles (our choice)
    process_noise_m: 0.05  # prediction noise added to Eq. 3 (our choice)
    max_speed_mps: 2.0  # velocity estimates clipped to this (our choice)
    velocity_gain: 0.3  # v low-passed: v = 0.7 v + 0.3 dx/T; 1.0 = Eq. 3's plain difference (our choice)

# --- mapping: ICP, occupancy grid, moving-object removal (section 4) ---
mapping:
  # The paper (section 4) names ICP [13] and subtraction of range data [14]
  # but gives no parameters: every value below is our choice.
  odometry_jump_m: 3.0        # an odometry step beyond this is a jump, not motion
  odometry_jump_deg: 90.0
  max_correction_m: 1.0       # ICP moving this far from odometry is a wrong lock...
  max_correction_base_m: 0.3  # ...or this plus max_correction_per_m x the odometry's step, when shorter (a spin in place: fhw 60, 62):
  max_correction_per_m: 0.3   # fhw rot 0.428 -> 0.399 deg, gross 0.62 -> 0.41 %; csail rot 0.674 -> 0.658; others and simulated unchanged (0.2: f079 4 new gross pairs, 0.25: 1)
  max_correction_deg: 30.0
  strong_match_residual_m: 0.02      # ...but a larger rotation is kept when ICP fits this well
  strong_match_inlier_fraction: 0.5  # (odometry can miss a turn: seattle scan 27 lost 80 deg)
  weak_overlay_score: 0.25          # a match (not strong) turning odometry by more than...
  weak_overlay_max_correction_deg: 10.0  # ...this needs the scans to overlay this well (fhw gross 1.03 -> 0.82 %; 0.3 / 5 deg: csail 2.22 -> 2.72, edmonton 0 -> 1.47)
  keyframe_trans_m: 0.7       # scans are matched to the last keyframe, a new one after this much motion...
  keyframe_rot_deg: 10.0      # ...or turn. Simulated suite (14 logs), walls within a cell on our ICP map >= 98 %:
                              # every scan 6 of 14, 0.3 m 5, 0.5 m 10, 0.7 m 12, 1.0 m 12, 1.5 m 8 (slides); Radish keyframes are farther apart
  keyframe_seed_score_margin: 0.05  # a match to an older keyframe overlaying this much worse than its seed slid: odometry
  poor_match_seed_score_margin: 0.0 # a poor match of the previous scan (rotation hypotheses compared) overlaying worse than trusted odometry:
                                    # odometry (fhw rot 0.432 -> 0.428 deg, gross 0.82 -> 0.62 %; edmonton ATE 0.79 -> 0.83 m; 0.01: fhw 0.428, 0.05: no change)
  degenerate_rematch_turn_deg: 8.0  # a corridor match turning odometry this much is matched again from the odometry's translation turned by half that:
                                    # csail gross 2.22 -> 1.98 % (246), ATE 0.91 -> 0.88 m, rot +0.001 deg; intel ATE 0.47 -> 0.48; 2 and 5 deg: fhw rot 0.399 -> 0.420
  match_free_space_margin: 10       # a match laying > this many more points of the two scans in each other's seen-free space than trusted odometry: odometry
                                    # (radish.yaml: csail gross 1.98 -> 1.73 % (53), rot 0.659 -> 0.638, ATE 0.88 -> 0.50 m; aces gross 0.91 -> 0.68 %;
                                    # f079 ATE 2.19 -> 2.25 m; 5: fhw rot 0.399 -> 0.404, edmonton ATE 0.83 -> 0.85; 20: aces 0.91 %; 40: no change;
                                    # simulated 21 logs unchanged (21 of 21); -1: off)
  revisit:                    # way back / loops: a new keyframe matched to a virtual scan of the old keyframes near it (trajectory_builder.cpp)
    min_path_m: 5.0           # simulated, walls within a cell on the ICP map (mean, lowest log) and ATE mean, off -> on (gain 0.5):
                              # seed 1 + 7 scenarios (21 logs) 99.79 % (98.62 paper-corridor) -> 99.81 % (98.91 lookalike-4), 0.0108 -> 0.0107 m,
                              # 21 of 21 both; seed 2 (14, held out) 99.71 % (98.83) -> 99.82 % (99.47), 0.0165 -> 0.0171 m, 13 of 14 both
                              # (return_obstacle-2's 2 person cells stay); worse: paper_corridor-10 ATE 0.009 -> 0.017 m (walls 100 -> 99.66 %).
                              # Radish: off in radish.yaml (every scan is a keyframe there: up to 1.9 ms/pair on csail)
    radius_m: 3.0
    max_correction_m: 0.05    # 0.2 m / 1 deg (gain 1): 18 of 21 (return_obstacle logs: followed-person cells)
    max_correction_deg: 0.3
    min_inlier_fraction: 0.6
    max_keyframes: 6          # the nearest 6 old keyframes (all within 3 m, gain 1: return_obstacle-3 3 person cells)
    gain: 0.5                 # share of each correction taken: its heading noise (+-0.1-0.25 deg) is the drift's size.
                              # 1.0: seed 1 walls mean 99.73 %, ATE 0.0132 m (paper_corridor-10 0.042); 0.3: seed 1 99.75 %, seed 2 99.84 %
    changed_margin_m: 0.15    # points of either view this far inside the other side's seen-free space changed between the passes: left out
                              # (return_obstacle's bin, seen on the way back only, pulled a revisit of return_obstacle-9 (seed 5) 4 cm along the
                              # corridor). Seeds 1-5 + 7 scenarios, 0 -> 0.15: 75 of 77 both, return_obstacle-9 person cells 2 -> 1, ICP ATE mean
                              # 0.0086 -> 0.0082 m (return_obstacle-1 0.022 -> 0.009, -3 0.026 -> 0.018; worse: return_obstacle-5 (seed 3)
                              # 0.007 -> 0.013); only return_obstacle logs change. 0.3: the same but seed 1 ATE 0.0073 -> 0.0076 m
                              # A revisit match weak along one direction (fusion.slide_sd_ratio, sd >= 1.5 x across) corrects only across it
                              # (session 8): 77 logs 75 -> 76 of 77 (return_obstacle-9 1 -> 0 person cells), ICP ATE mean 0.0068 -> 0.0060 m,
                              # walls mean 99.93 -> 99.92 %; worse: return_obstacle-2 (seed 2) 1 -> 2 person cells, return_obstacle-1 (seed 4)
                              # 0.009 -> 0.012 m, paper_corridor-2 (seed 4) 0.007 -> 0.011 m. Revisit off instead: 76 of 77, 0.0063 m
  points:
    max_range_m: 30.0         # farther returns are too sparse to match
    normal_half_window: 3     # line fit over 7 neighbouring beams
    normal_max_gap_m: 0.3
    normal_max_flatness: 0.2
  icp:                        # point-to-line ICP in the spirit of Censi's PLICP
    max_iterations: 60
    max_corr_dist_start_m: 1.0  # keyframes ~1 m / 20 deg apart: start wide...
    max_corr_dist_end_m: 0.25   # ...and shrink
    gate_shrink: 0.5          # narrowed each time the pose settles (coarse to fine)
    settle_trans_m: 0.02
    settle_rot_rad: 0.004
    trim_fraction: 0.1
    trim_by_surface_distance: true  # rank by distance to the reference's surface; by point distance it dropped one corridor wall's grazing part (rotation bias)
    cauchy_min_m: 0.01
    cauchy_gate_share: 0.25   # robust scale >= this share of the gate (annealing)
    converge_trans_m: 5.0e-4
    converge_rot_rad: 5.0e-5
    min_correspondences: 20
    min_inlier_fraction: 0.3
    good_inlier_fraction: 0.6
    hypothesis_rot_step_deg: 10.0
    hypothesis_rot_count: 2
    hypothesis_early_stop: true  # +-20 deg only when +-10 found nothing good (time)
    hypothesis_by_score: true    # rotation hypotheses chosen by the correlative score, not the inlier count (fhw)
    score_sigma_m: 0.05       # correlative score: Gaussian kernel around the reference points...
    score_resolution_m: 0.05  # ...rasterised into a lookup table of this cell
    score_max_range_m: 15.0
    degenerate_score_margin: 0.08  # a corridor match off odometry kept when its overlay scores this much better (csail 331); 0.0-0.02 made aces worse
    degenerate_ratio: 0.02    # corridor test: eigenvalue share of the largest
  pcl_icp:                    # baseline: PCL point-to-point ICP, 2-D estimation
    max_iterations: 50
    max_corr_dist_m: 0.5
    transformation_epsilon: 1.0e-8
    fitness_epsilon: 1.0e-6
  fusion:                     # our ICP's match Kalman-fused with the odometry from its keyframe by their information (odometry_fusion.hpp)
    enabled: true             # simulated suite + 7 scenarios (21 logs): >= 98 % walls and no person cell 16 -> 19 of 21,
                              # ICP ATE mean 0.020 -> 0.011 m (occlusion-2 0.146 -> 0.02 m); Radish: configs/radish.yaml
    odometry_sigma_rel: 0.02  # translation sd per step, share of its length (the simulator's wheel slip is 1-4 %)
    odometry_sigma_floor_m: 1.0e-4
    odometry_turn_sigma_rel: 0.02            # heading sd per step, share of its turn (simulator: 2 %)...
    odometry_heading_sigma_deg_per_m: 0.1    # ...plus this per metre (drift 0.002 rad/s at ~0.6 m/s is ~0.2 deg/m)
    odometry_heading_sigma_floor_deg: 0.02   # ...plus this per step (drift 0.002 rad/s at 10 Hz: 0.011 deg)
    match_information_scale: 0.3  # share of the point-to-line Hessian's information that counts (same 21 logs, 0.1 / 0.3 / 1.0:
                                  # logs missed 3 / 2 / 3, ICP ATE mean 0.010 / 0.011 / 0.015 m, followed-person cells 0 / 0 / 4)
    gate_chi2: 13.82          # 2-DoF chi-square 99.9 % (translation): beyond it, the match alone...
    slide_sd_ratio: 1.5       # ...unless its sd along its weakest direction is >= this x across and it agrees with odometry across:
                              # it slid along a corridor, the odometry's length is taken (0: off). Session 8, 2.0 -> 1.5 (77 logs, seeds 1-5 +
                              # 7 scenarios): paper_corridor-12 (seed 4) ATE 0.093 -> 0.016 m, walls 98.12 -> 99.83 % (scans 257-262 slid 17 cm
                              # at 1.7-2.0x), lookalike-2 (seed 3) 0.038 -> 0.006 m; worse: static_colour_object-8 (seed 1) 0.0087 -> 0.0113 m;
                              # ICP ATE mean 0.0082 -> 0.0068 m, walls mean 99.89 -> 99.93 % (lowest 99.39), 75 of 77 both; 1.0: the same.
                              # The same ratio tells a revisit match's weak direction (revisit above).
    max_slip_fraction: 0.75   # beyond the gate and no slide, a match this share of the odometry's distance from the keyframe...
    max_slip_floor_m: 0.01    # ...plus this away from the odometry implies a slip the wheels do not make: odometry (0: off). Session 8:
                              # lookalike-11 (seed 6) scan 244 locked 13.75 cm off on 13.6 cm driven (aliasing): ATE 0.062 ->
                              # 0.006 m, walls 97.33 -> 99.86 %; seeds 1-5, 7 and the 7 scenarios (91 logs with seed 6): no other log changes
                              # (seed 6: 13 -> 14 of 14). 0.2: the same. The wheel-slip case kept: 0.3 m on 0.5 m (60 %) stays the match's
                              # Session 7, off -> 2.0:
                              # ICP ATE mean seed 1 + 7 scenarios 0.0107 -> 0.0063 m, seed 2 0.0171 -> 0.0087 m; return_obstacle-2 person
                              # cells 2 -> 1; walls within a cell mean 99.81 -> 99.73 % (return_obstacle-3 99.94 -> 98.79) and 99.82 -> 99.90 %;
                              # 21 of 21, 13 of 14 both. 2.5: seed 2 ATE 0.0155 m (return_obstacle-2's slides claim 2.3-2.8x); 3: 0.0169 m
  grid:
    resolution_m: 0.05        # the issue's default
    log_odds_hit: 0.85
    log_odds_free: -0.4
    log_odds_min: -2.0
    log_odds_max: 3.5
    occupied_above: 0.5
    free_below: -0.3
    max_map_range_m: 20.0
    max_range_clear_m: 10.0   # no-return beams clear this far, never prove see-through
    see_through_margin_m: 0.25
    min_see_through: 3        # scans seeing through a once-hit cell: a moving object
    grazing_keep_cells: 0.75  # a beam clears nothing where it runs within 3/4 of a cell of the surface it hit. 0 -> 0.5 (session 6, 21 logs): walls within a
                              # cell >= 98 % and no person cell 19 -> 21 of 21 (lookalike-4 95.8 -> 98.9 %). 0.5 -> 1.0 (session 8): a wall near the far
                              # edge of its cells was cleared by its own grazing beams: the true poses of paper_corridor-1 (seed 3) moved 5 mm gave
                              # 97.0 % (1.0: 99.8 %); seeds 1-5 + 7 scenarios (77 logs) 74 -> 75 of 77, walls mean 99.72 -> 99.88 %, person cells 3 -> 3
                              # (0.75: 75 of 77, 99.84 %). Session 6 saw a followed-person cell on return_obstacle-3 at 0.7 and 1.0: not since (0 cells).
                              # 1.0 -> 0.75 (end of session 8, all other changes in): 91 logs (seeds 1-7 + scenarios) 104 of 105 both, walls mean
                              # 99.92 -> 99.88 %, lowest 98.75 -> 98.66 %; missions (L+C, seeds 1-6, home error mean): paper_corridor 0.141 -> 0.113 m
                              # (seed 1 0.227 -> 0.116), return_obstacle 0.105 -> 0.119 m (0.5: 0.113 and 0.124 m)
    followed_person_radius_m: 0.4  # beams ending this near a tracked person (target or other) mark nothing
    appear_free_log_odds: -1.2  # a hit in a cell free with all 8 neighbours (~4 passes): someone walked in, no mark...
    appear_persist_scans: 10    # ...unless hit in this many scans without being seen through: a new obstacle
    margin_m: 2.0

# --- planning: Laplace potential (section 5) ---
planning:
  # The paper gives no robot size; 0.25 m is a typical radius of the small
  # wheeled base it shows (our choice). MovingAI maps (1 m per cell, no
  # metric scale) are planned with radius 0 by the benchmark.
  robot_radius_m: 0.25
  unknown_is_obstacle: true   # our choice: never return through unmapped space
  solver: multigrid           # multigrid (log-space Newton, the fast one), direct (LDL^T), or red_black_sor (the reference)
  residual_tol: 1.0e-6        # relative Laplace residual at which both solvers stop (our choice)
  max_sweeps: 200000
  sor_omega: 1.0              # 1 = red-black Gauss-Seidel (the reference); see planning_options.hpp
  threads: 0                  # OpenMP threads of the SOR reference and of multigrid's F/J evaluation; 0 = all cores. On a busy machine use 1 (bench-potential, rooms/8room_000, buffers reused: idle, 2 threads 197-202 ms against 1 thread 222-227; with the other core loaded, load 3.4, 2 threads 350-360 against 230-244, the barrier waiting for the descheduled thread)
  step_cells: 0.5             # gradient-descent step, cells (our choice)
  resolve_budget_per_cell: 10.0  # work-list re-solve (direct / red_black_sor) gives up (full solve) after this many updates per free cell
  newton_max_steps: 60        # multigrid: Newton steps before giving up (a RuntimeError; typically 3-12 are needed)
  newton_linear_rel: 1.0e-3   # multigrid: a Newton step that is redone (it blew the residual up) is solved to this relative residual
  newton_linear_iterations: 1 # multigrid: BiCGStab iterations per Newton step otherwise (inexact Newton; our choice, tuned for speed)
  multigrid_method: linear    # multigrid: 'linear' = Newton until linear_switch_residual, then one solve of the equation's exact linear form in phi = exp(U0 - U) (10-30 % less CPU than 'newton' on MovingAI 512x512, measured); 'newton' = inexact Newton to the end
  linear_switch_residual: 1.0e-2  # multigrid linear: Newton's residual at which the linear form takes over (our choice: 1e-1 made maze512-1-0 need 28 BiCGStab its, 1e-3 only added Newton steps)
  linear_max_iterations: 100  # multigrid linear: BiCGStab iterations before the linear form gives up and Newton finishes (it needs 2-7 on the maps measured)
  resolve_near_field_residual: 0.1  # multigrid re-solve: log-space Gauss-Seidel around a new obstacle where a cell's residual exceeds this, then the linear form over the map without Newton steps (0 = Newton first, as a cold solve). Why: Newton's steps cost a Galerkin product and an evaluate each over the whole map for a change that is nats only near the obstacle; the local relaxation takes that part for ~0.1 ms. 0.01 relaxed 10k-144k cells for the same BiCGStab count; without it (straight from the previous U) the linear form failed on random512-10-0
  resolve_linear_max_iterations: 30  # multigrid re-solve: BiCGStab iterations before the near field's linear form gives up for a full solve (it needs 3-12 where it works). Why a full solve and not Newton: where it failed (rooms/16room_000, bench-planners problem 2) Newton from the previous U stalled too (4.7 s, then the direct solve); the full solve from its initial guess took 0.55 s with the failed 30 iterations

# --- control: follow and return controllers (sections 2, 5) ---
control:
  # The paper gives the Pioneer 3's top speed (400 mm/s) and no control law;
  # the laws are toolkit/control's: v = speed_gain (d - follow_distance_m)
  # cos(bearing), w = turn_gain bearing while following; pure pursuit home.
  max_speed_mps: 0.4        # the paper's Pioneer 3
  max_turn_radps: 1.0       # our choice
  max_accel_mps2: 0.5       # our choice
  follow_distance_m: 1.5    # our choice: the paper follows "at a distance"
  speed_gain: 0.8           # our choice; a person walking at v is followed at follow_distance_m + v / speed_gain
  turn_gain: 1.5            # our choice
  return_lookahead_m: 0.5   # our choice: two robot radii
  goal_tolerance_m: 0.1     # our choice: home within 10 cm of the path's end

# --- mission: the robot's runtime loop (toolkit/robot; `tagalong mission`) ---
mission:
  # The paper re-solves the potential when "an obstacle appears" (section 5)
  # and says no more; how a new obstacle is told from a passer-by is ours.
  new_obstacle_max_range_m: 4.0     # our choice: returns nearer than this count
  new_obstacle_wall_margin_m: 0.15  # our choice: 3 cells from walls, above the way back's dead-reckoning drift
  new_obstacle_persist_scans: 8     # our choice: a cell hit in 8 of the last 10 scans (1 s at 10 Hz) stays: a walker moves on
  new_obstacle_window_scans: 10
  new_obstacle_path_margin_m: 0.1   # our choice: re-solve when a new obstacle comes within robot radius + this of the path ahead
  localize_on_return: true          # our choice: each return scan aligned (PLICP) to a virtual scan of the map and Kalman-fused with the odometry; false = dead reckoning
  localize_max_correction_m: 0.3    # our choice: a per-scan match beyond this is a wrong lock, refused outright
  localize_max_correction_deg: 10.0
  localize_max_range_m: 4.0         # our choice: only near returns are matched (far ones, seen the other way round, pull a corridor's length onto map artefacts)
  localize_odometry_sigma_rel: 0.02 # our choice: odometry error 2 % of the distance / turn (the simulator's slip is 1-4 %)
  localize_heading_drift_degps: 0.17  # our choice: 0.003 rad/s, above the simulator's 0.002
  localize_match_covariance_scale: 1.0  # PLICP's covariance as it comes (right shape, uncalibrated scale)
  localize_gate_chi2: 11.34         # a match farther than this (Mahalanobis^2, 3 dof, 99 %) from the prediction is refused
  footprint_radius_m: 0.25          # our choice: the Pioneer 3's half-width; the robot's footprint on the way out is free (0 to 5 m)

# --- node: the robot's ROS1 node (toolkit/robot/ros_node; tagalong_node) ---
node:
  # ROS scans and images do not say where their sensors sit; the paper's do
  # not move, so the mounts are configured here (a tf tree is not read).
  base_frame: base_link       # frame of ~start and ~target
  map_frame: map              # frame of ~path (the odometry frame at the start)
  laser_x_m: 0.0              # our choice: the laser at the base centre (the paper gives only its height) ...
  laser_y_m: 0.0
  laser_yaw_deg: 0.0
  laser_height_m: 0.3         # ... 300 mm above the floor (paper)
  camera_x_m: 0.0
  camera_y_m: 0.0
  camera_z_m: 0.8             # the paper's camera, 800 mm above the floor
  camera_yaw_deg: 0.0
  camera_pitch_deg: 0.0
  camera_roll_deg: 0.0
  odometry_max_gap_s: 0.2     # our choice: a scan with no odometry sample within 0.2 s of it has none (2 scans at 10 Hz)
  image_max_age_s: 0.5        # our choice: an image more than 0.5 s from the scan is not used (the person walks ~0.5 m in that time)
