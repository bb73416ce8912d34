# Real pedestrians: four tracks of the ETH "hotel" sequence (Pellegrini et
# al. 2009, obsmat.txt) replayed in a 4 m wide hall while the robot follows
# a scripted target. The hotel walkers go along the entrance (file y from +4
# to -9 m, or back); rotated by 90 deg and offset they walk along the hall,
# two pairs towards the robot and one pair the same way. Needs
# ../shared/data/trajectories: without it `tagalong simulate` stops with an
# error naming people[1].trajectory.file, and the tests skip visibly.
# Not in suite.yaml, so suites run where the data is absent.
name: eth-hotel-replay
family: eth_replay
seed: 11
duration_s: 40
world:
  corridor: {length_m: 18, width_m: 4.0}
people:
  - role: target
    clothes: {shirt: [40, 110, 190], trousers: [40, 40, 50]}
    appearance: inria
    path: [{x_m: 2.0, y_m: -0.9}, {x_m: 15.0, y_m: -0.9, speed_mps: 0.38}]
  - role: pedestrian
    appearance: inria
    leave_at_end: true
    trajectory: {file: trajectories/hotel/obsmat.txt, id: 106, rotation_deg: 90, offset_m: [5.5, -2.0], start_s: 3}
  - role: pedestrian
    appearance: inria
    leave_at_end: true
    trajectory: {file: trajectories/hotel/obsmat.txt, id: 107, rotation_deg: 90, offset_m: [5.5, -2.0], start_s: 3}
  - role: pedestrian
    appearance: inria
    leave_at_end: true
    trajectory: {file: trajectories/hotel/obsmat.txt, id: 24, rotation_deg: 90, offset_m: [6.0, -0.6], start_s: 0}
  - role: pedestrian
    appearance: inria
    leave_at_end: true
    trajectory: {file: trajectories/hotel/obsmat.txt, id: 25, rotation_deg: 90, offset_m: [6.0, -0.6], start_s: 0}
robot: {x_m: 0.5, y_m: -0.9}
