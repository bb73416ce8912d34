# The paper's experiment (section 6): a corridor about 2 m wide with metal and
# concrete walls and vinyl flooring, two pedestrians; the robot follows the
# target to a goal, then drives back to its start. Lengths and speeds are our
# choice (the paper gives none); the target walks at about the Pioneer's
# 0.4 m/s so that the robot can keep up.
name: paper-corridor
family: paper_corridor
seed: 1
duration_s: 85
rate_hz: 10
world:
  corridor: {length_m: 20, width_m: 2.0}
  wall_material: concrete
people:
  - role: target
    height_m: 1.72
    clothes: {shirt: [190, 40, 40], trousers: [40, 45, 60]}
    appearance: inria
    path:
      - {x_m: 2.0, y_m: 0.0}
      - {x_m: 8.0, y_m: 0.2, speed_mps: 0.38}
      - {x_m: 14.0, y_m: -0.1, speed_mps: 0.38}
  - role: pedestrian
    height_m: 1.65
    clothes: {shirt: [60, 140, 70], trousers: [70, 60, 50]}
    appearance: inria
    start_s: 6
    leave_at_end: true
    path: [{x_m: 19.0, y_m: -0.6}, {x_m: 0.8, y_m: -0.6, speed_mps: 1.1}]
  - role: pedestrian
    height_m: 1.80
    clothes: {shirt: [220, 220, 210], trousers: [30, 30, 35]}
    appearance: inria
    start_s: 20
    leave_at_end: true
    path: [{x_m: 19.0, y_m: 0.6}, {x_m: 0.8, y_m: 0.6, speed_mps: 0.9}]
robot: {x_m: 0.5, y_m: 0.0, theta_deg: 0, return_home: true}
