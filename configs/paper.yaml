# The seed paper's parameters (000_a1e811d0c5e5dde4.txt). Every options
# struct in the code has these values as its defaults; a test checks that
# loading this file changes nothing. Where the paper is vague, the choice is
# ours and the comment says so. Each module owns one top-level section.

# --- vision: HOG and the boosted classifier (section 3.3) ---
hog: {}
boost: {}

# --- laser: representative points and leg templates (section 3.2) ---
laser: {}

# --- tracking: cues, fusion, particle filter (sections 3.1, 3.4, 3.5) ---
tracking: {}

# --- mapping: ICP, occupancy grid, moving-object removal (section 4) ---
mapping: {}

# --- planning: Laplace potential (section 5) ---
planning: {}
