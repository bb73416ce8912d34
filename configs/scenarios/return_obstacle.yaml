# The way back holds an obstacle that was not there on the way out: a bin
# appears ON the outward trail after the robot has passed it, before it
# returns; the planner (robot.return_planner: laplace) re-plans round it when
# the laser first sees it.
name: return-obstacle
family: return_obstacle
seed: 6
duration_s: 62
world:
  corridor: {length_m: 16, width_m: 2.0}
  obstacles:
    - {shape: box, x_m: 6.0, y_m: 0.0, size_x_m: 0.5, size_y_m: 0.4, height_m: 0.9, colour: [90, 90, 200], appear_s: 27}
people:
  - role: target
    clothes: {shirt: [210, 120, 30], trousers: [40, 40, 60]}
    appearance: inria
    path: [{x_m: 2.0, y_m: 0.0}, {x_m: 11.0, y_m: 0.0, speed_mps: 0.38}]
robot: {x_m: 0.5, y_m: 0.0, return_home: true}
