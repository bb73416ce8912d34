# The seed paper's parameters (000_a1e811d0c5e5dde4.txt). Every options
# struct in the code has these values as its defaults; a test checks that
# loading this file changes nothing. Where the paper is vague, the choice is
# ours and the comment says so. Each module owns one top-level section.

# --- vision: HOG and the boosted classifier (section 3.3) ---
# The paper names HOG + Real AdaBoost trained on Daimler but gives no layout;
# ours is the issue's OpenCV reference on the 18x36 crops: 6x6 blocks of 3x3
# cells, stride 3, 9 unsigned bins, L2-Hys clip 0.2 -> 1,980 dimensions.
hog:
  window: [18, 36]
  block: [6, 6]
  block_stride: [3, 3]
  cell: [3, 3]
  bins: 9
  l2hys_clip: 0.2
  win_sigma: -1          # <= 0: (block_w + block_h) / 8, as cv::HOGDescriptor
  gamma_correction: false
  signed_gradient: false
boost: {}

# --- laser: representative points and leg templates (section 3.2) ---
laser:
  leg_gap_m: 0.5        # W of Eq. 1-2, 7; the paper gives no value (our choice, spans an open stance)
  t_max_mm: 700         # T_max of Eq. 5 (paper, section 6.2)
  leg_radius_m: 0.06    # leg cross-section used to draw the templates (our choice)
  gap_min_depth_m: 0.1  # Eq. 1 fills a beam only if both sides are nearer by this (our reading, noise margin)
  sample_bin_m: 0.01    # templates sampled per distance in 1 cm bins (A depends on U, Eq. 7)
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
tracking: {}

# --- mapping: ICP, occupancy grid, moving-object removal (section 4) ---
mapping: {}

# --- planning: Laplace potential (section 5) ---
planning: {}
