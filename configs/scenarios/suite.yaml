# Draws varied logs from the six families (tagalong simulate --suite).
seed: 1
families:
  - {scenario: paper_corridor.yaml, weight: 2}
  - {scenario: crossing.yaml, weight: 1}
  - {scenario: lookalike.yaml, weight: 1}
  - {scenario: static_colour_object.yaml, weight: 1}
  - {scenario: occlusion.yaml, weight: 1}
  - {scenario: return_obstacle.yaml, weight: 1}
vary:
  target_speed_scale: [0.85, 1.1]
  pedestrian_speed_scale: [0.8, 1.25]
  extra_pedestrians_max: 2
  recolour: true
  laser_noise_sigma_m: [0.005, 0.02]
  odometry_slip_sigma: [0.01, 0.04]
  lighting_variation: [0.1, 0.4]
