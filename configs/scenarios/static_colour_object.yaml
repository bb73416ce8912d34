# A static object in the target's colour (the paper's Fig. 16): a box as
# tall as a torso, by the wall ahead, wearing the target's own colours.
# texture: target = a patchwork of the target's INRIA cut-out (its opaque
# 8 cm cells in a shuffled order, lit like the target), so the object's
# hue-saturation histogram is the target's and colour alone is fooled, as in
# the paper, while its laser outline (a flat face) and its picture (no person
# shape) are not a person's, so L and H must reject it. Before (session 3) the
# box was flat in the shirt's median colour, one H-S bin against the
# textured cut-out's spread, and C never ranked it above the target (Table 1
# of C alone 1.000 on this family). With a procedural target the box keeps
# the plain shirt colour.
name: static-colour-object
family: static_colour_object
seed: 4
duration_s: 32
world:
  corridor: {length_m: 16, width_m: 2.0}
  obstacles:
    - {shape: box, x_m: 7.0, y_m: -0.7, size_x_m: 0.5, size_y_m: 0.4, height_m: 1.3, colour: [40, 160, 60], texture: target}
people:
  - role: target
    clothes: {shirt: [40, 160, 60], trousers: [50, 50, 60]}
    appearance: inria
    path: [{x_m: 2.0, y_m: 0.2}, {x_m: 12.0, y_m: 0.2, speed_mps: 0.36}]
robot: {x_m: 0.5, y_m: 0.0}
