# The paper's observation (position, motion, camera, speed, wall distances, detected targets)
# against one that adds the time left (fast.yaml's default: paper + time) and one that also
# adds the team's coverage memory. 3 drones, 3 targets, fast settings, evaluated on 500
# paired episodes.
# Session-sized: one seed and 5 M world-steps per trial; for a fuller run use seeds
# [0, 1, 2] and drop the total_steps override. Expected runtime on 2 cores: about 15 minutes.
#   dronesearch sweep configs/sweeps/features.yaml
name: features
description: "Observation: paper features vs + time vs + time + coverage memory"
# The figures in docs/REPRODUCTION.md were measured with fast.yaml as it was before the
# issue-9 study, kept as ablations/fast_untuned.yaml; a rerun with today's fast.yaml is pending.
base: ../ablations/fast_untuned.yaml
grid:
  world.observation.features: [[paper], [paper, time], [paper, time, coverage]]
overrides:
  train.total_steps: 5000000
  world.n_drones: 3
  world.n_targets: 3
seeds: [0]
eval:
  episodes: 500
  policies: [learned, wall_avoiding]
