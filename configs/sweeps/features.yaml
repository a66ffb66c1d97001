# The paper's observation (position, motion, camera, speed, wall distances, detected targets)
# against one that adds the episode time and the team's coverage memory. 3 drones,
# 3 targets, fast settings, evaluated on 500 paired episodes.
# Expected runtime on 2 cores (--workers 2): 6 trials x (600 s training + ~1 min
# evaluation) in 3 rounds, about 35 minutes.
#   dronesearch sweep configs/sweeps/features.yaml
name: features
description: "Observation: paper features vs paper + time + coverage memory"
base: ../fast.yaml
grid:
  world.observation.features: [[paper], [paper, time, coverage]]
overrides:
  world.n_drones: 3
  world.n_targets: 3
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, wall_avoiding]
