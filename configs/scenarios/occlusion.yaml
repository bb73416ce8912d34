# Occlusion by a passer-by: a person steps out of a door, stops in the line
# of sight between the robot and the target, then walks on.
name: occlusion
family: occlusion
seed: 5
# The passer-by stops on purpose in the 1.5 m gap between robot and target
# (0.75 m from each, no contact): the social-force avoidance would push it
# out of the line of sight, so it is off for this family.
avoid_collisions: false
duration_s: 32
world:
  corridor:
    length_m: 16
    width_m: 2.0
    doors:
      - {x_m: 6.0, side: left, width_m: 1.0, room_depth_m: 2.5, room_width_m: 2.5}
      - {x_m: 6.0, side: right, width_m: 1.0, room_depth_m: 2.5, room_width_m: 2.5}
people:
  - role: target
    clothes: {shirt: [150, 40, 160], trousers: [40, 40, 40]}
    appearance: inria
    path: [{x_m: 2.0, y_m: 0.0}, {x_m: 12.0, y_m: 0.0, speed_mps: 0.36}]
  - role: pedestrian
    clothes: {shirt: [90, 90, 95], trousers: [40, 50, 70]}
    appearance: inria
    start_s: 10.5
    leave_at_end: true
    path:
      - {x_m: 6.0, y_m: 2.5}
      - {x_m: 6.0, y_m: 0.0, speed_mps: 1.0, pause_s: 1.5}
      - {x_m: 6.0, y_m: -2.5, speed_mps: 1.0}
robot: {x_m: 0.5, y_m: 0.0}
