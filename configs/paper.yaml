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
planning:
  # The paper gives no robot size; 0.25 m is a typical radius of the small
  # wheeled base it shows (our choice). MovingAI maps (1 m per cell, no
  # metric scale) are planned with radius 0 by the benchmark.
  robot_radius_m: 0.25
  unknown_is_obstacle: true   # our choice: never return through unmapped space
  solver: direct              # direct LDL^T, or red_black_sor (the reference)
  residual_tol: 1.0e-6        # relative Laplace residual at which both solvers stop (our choice)
  max_sweeps: 200000
  sor_omega: 0.0              # 0 = optimal omega of a square of the map's size
  threads: 0
  step_cells: 0.5             # gradient-descent step, cells (our choice)
  resolve_budget_per_cell: 40.0
