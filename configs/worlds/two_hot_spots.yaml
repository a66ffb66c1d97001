# fast.yaml in a world where targets are likelier in two places: two Gaussian hot spots (sigma
# 4 m) hold 80% of the targets, 40% each, and the other 20% are uniform over the area. One
# spot lies near the start corner (15, 5), the other at the far side (45, 40). Every drone also
# observes the prior (`prior`: where the prior mass of its own unswept cells lies, and how
# much is left). Baselines: `dronesearch eval --config worlds/two_hot_spots --policies
# lawnmower prior_lawnmower random`.
base: ../fast.yaml
name: two_hot_spots
world:
  targets_prior:
    hot_spots:
      - {centre_m: [15.0, 5.0], sigma_m: 4.0, weight: 0.4}
      - {centre_m: [45.0, 40.0], sigma_m: 4.0, weight: 0.4}
    uniform_weight: 0.2
  observation:
    features: [paper, time, frontier, stagnation, prior]
