# A look-alike: a pedestrian in the target's clothes walks beside it, in view
# for most of the run (the paper's stated failure case, section 7).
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
