# The paper's observation (position, motion, camera, speed, wall distances, detected targets)
# against one that adds the time left (fast.yaml's default: paper + time) and one that also
# adds the team's coverage memory. 3 drones, 3 targets, fast settings, evaluated on 500
# paired episodes.
# Expected runtime on 2 cores (--workers 2): 9 trials x (600 s training + ~1 min
# evaluation) in 5 rounds, about 1 hour.
#   dronesearch sweep configs/sweeps/features.yaml
name: features
description: "Observation: paper features vs + time vs + time + coverage memory"
base: ../fast.yaml
grid:
  world.observation.features: [[paper], [paper, time], [paper, time, coverage]]
overrides:
  world.n_drones: 3
  world.n_targets: 3
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, wall_avoiding]
