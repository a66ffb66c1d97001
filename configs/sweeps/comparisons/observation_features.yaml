# The observation: the paper's features alone, + the battery left (`time`), + a coverage memory
# (`coverage`), on variants/sb3_a2c_defaults.yaml, 3 x 3, one seed. Results:
# docs/results/observation-features.md. Expected runtime on 2 cores: 3 trials, about 15 minutes.
#   dronesearch sweep configs/sweeps/comparisons/observation_features.yaml
name: observation_features
description: "Observation: paper features vs + time vs + time + coverage memory"
base: ../../variants/sb3_a2c_defaults.yaml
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
