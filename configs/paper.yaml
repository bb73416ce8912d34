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
laser: {}

# --- tracking: cues, fusion, particle filter (sections 3.1, 3.4, 3.5) ---
tracking: {}

# --- mapping: ICP, occupancy grid, moving-object removal (section 4) ---
mapping: {}

# --- planning: Laplace potential (section 5) ---
planning: {}
