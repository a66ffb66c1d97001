# Fig. 8 of the paper: 3 drones, 2 to 6 targets, fast.yaml, three seeds, 500 paired evaluation
# episodes. Results: docs/results/fig8-targets.md. Expected runtime on 2 cores: 15 trials of about
# 6 minutes, about 40 minutes.
#   dronesearch sweep configs/sweeps/paper/fig8_targets.yaml --workers 2
name: fig8_targets
description: "Fig. 8: 3 drones, 2..6 targets, 500 evaluation episodes"
base: ../../fast.yaml
grid:
  world.n_targets: [2, 3, 4, 5, 6]
overrides:
  world.n_drones: 3
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, lawnmower]
