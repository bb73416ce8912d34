# Crossing pedestrians: two people cross the corridor from door to door
# between the robot and the target.
name: crossing
family: crossing
seed: 2
duration_s: 36
world:
  corridor:
    length_m: 16
    width_m: 2.0
    doors:
      - {x_m: 8.0, side: left, width_m: 1.0, room_depth_m: 3.0, room_width_m: 2.5}
      - {x_m: 8.0, side: right, width_m: 1.0, room_depth_m: 3.0, room_width_m: 2.5}
      - {x_m: 11.0, side: left, width_m: 1.0, room_depth_m: 3.0, room_width_m: 2.5}
      - {x_m: 11.0, side: right, width_m: 1.0, room_depth_m: 3.0, room_width_m: 2.5}
people:
  - role: target
    clothes: {shirt: [30, 90, 180], trousers: [50, 50, 50]}
    appearance: inria
    path: [{x_m: 2.0, y_m: 0.0}, {x_m: 13.0, y_m: 0.0, speed_mps: 0.36}]
  - role: pedestrian
    clothes: {shirt: [200, 170, 40], trousers: [40, 40, 80]}
    appearance: inria
    start_s: 16.0
    leave_at_end: true
    path: [{x_m: 8.0, y_m: 3.0}, {x_m: 8.0, y_m: -3.0, speed_mps: 1.0}]
  - role: pedestrian
    clothes: {shirt: [120, 40, 120], trousers: [90, 80, 60]}
    appearance: inria
    start_s: 24.0
    leave_at_end: true
    path: [{x_m: 11.0, y_m: -3.0}, {x_m: 11.0, y_m: 3.0, speed_mps: 1.1}]
robot: {x_m: 0.5, y_m: 0.0}
