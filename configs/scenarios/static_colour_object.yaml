# A static object in the target's colour (the paper's Fig. 16): a box as
# tall as a torso, the colour of the target's shirt, by the wall ahead.
name: static-colour-object
family: static_colour_object
seed: 4
duration_s: 32
world:
  corridor: {length_m: 16, width_m: 2.0}
  obstacles:
    - {shape: box, x_m: 7.0, y_m: -0.7, size_x_m: 0.5, size_y_m: 0.4, height_m: 1.3, colour: [40, 160, 60]}
people:
  - role: target
    clothes: {shirt: [40, 160, 60], trousers: [50, 50, 60]}
    appearance: inria
    path: [{x_m: 2.0, y_m: 0.2}, {x_m: 12.0, y_m: 0.2, speed_mps: 0.36}]
robot: {x_m: 0.5, y_m: 0.0}
