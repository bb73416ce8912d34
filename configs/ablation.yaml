# The cue ablation (tagalong ablate): the paper's tracker with each cue subset.
base: paper.yaml
tracking:
  # Every representative point gets V, so that the Table 1 measure (is the
  # highest-valued point on the target?) sees the distractors wherever they are.
  eval_scope: all
ablation:
  subsets: [L, H, C, L+H, L+C, H+C, L+H+C]
  seed: 1
  match_radius_m: 0.3   # Table 1 / "within" / swap radius
  swap_min_frames: 5    # a swap = estimate on another person (and off the target) for 5 frames in a row (0.5 s; our choice)
