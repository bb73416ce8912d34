# A look-alike: a pedestrian in the target's clothes walks beside it, in view
# for most of the run (the paper's stated failure case, section 7).
# appearance: like_target draws the look-alike from the target's own INRIA
# cut-out (or its procedural clothes), so the two share their colour
# statistics exactly. Measured (session 4, tagalong hog-check --every 10 on
# the 14-log suite, logs 004 and 011): C at the target 0.981 / 0.986 against
# 0.932 / 0.967 at the look-alike, the target's higher in 100 % / 87 % of the
# frames. What is left to C is context, not clothes: the region is 0.5 m
# wide and holds background beside the person, the target's model was taken
# at the target's own place (the distance, side of the corridor and size in
# the picture it keeps while followed), and the look-alike walks 0.8 m ahead
# on the other side.
name: lookalike
family: lookalike
seed: 3
duration_s: 30
world:
  corridor: {length_m: 16, width_m: 2.0}
people:
  - role: target
    clothes: {shirt: [200, 60, 30], trousers: [40, 40, 60]}
    appearance: inria
    path: [{x_m: 2.0, y_m: 0.35}, {x_m: 12.0, y_m: 0.35, speed_mps: 0.36}]
  - role: pedestrian
    clothes: {shirt: [200, 60, 30], trousers: [40, 40, 60]}
    appearance: like_target  # the target's own look: its cut-out, or its clothes
    path: [{x_m: 2.8, y_m: -0.45}, {x_m: 13.0, y_m: -0.45, speed_mps: 0.37}]
robot: {x_m: 0.5, y_m: 0.0}
