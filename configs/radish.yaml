# The Radish logs (../shared/data/carmen, tagalong map-eval --config configs/radish.yaml):
# the mapping of paper.yaml without the odometry fusion. Their odometry is not wheel odometry
# with a known error model but increments recovered from ODOM lines against the corrected poses
# (shared/data README: 2-9 cm, 0.2-3.6 deg per step, keyframes ~0.8 m apart). Fused at paper.yaml's
# model it made aces gross 0.91 -> 1.14 % and fhw 0.82 -> 1.03 %; at 10 % of the step fhw 1.23 %
# (session 6, issue-6 notes).
base: paper.yaml
mapping:
  fusion:
    enabled: false
