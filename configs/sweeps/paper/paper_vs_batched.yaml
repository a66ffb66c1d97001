# The paper's Table I settings (paper.yaml: one world, the paper's learner) against the batched
# settings with SB3's A2C defaults (variants/sb3_a2c_defaults.yaml), 3 drones x 3 targets, one
# seed. Results: docs/results/table1-settings.md. Expected runtime on 2 cores: 2 trials, about 12
# minutes.
#   dronesearch sweep configs/sweeps/paper/paper_vs_batched.yaml
name: paper_vs_batched
description: "Table I settings (paper.yaml) vs batched settings (variants/sb3_a2c_defaults.yaml), 3 drones, 3 targets"
grid:
  base: [../../paper.yaml, ../../variants/sb3_a2c_defaults.yaml]
overrides:
  world.n_drones: 3
  world.n_targets: 3
seeds: [0]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, lawnmower]
