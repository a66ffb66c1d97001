# Fig. 5 and Fig. 6 of the paper: fast.yaml at 3 drones x 3 targets, five seeds, each team
# evaluated on 500 paired episodes against the baselines. Results: docs/results/fig5-training.md
# and docs/results/fig6-evaluation.md. Expected runtime on 2 cores: 5 trials of about 6 minutes of
# training plus 2 minutes of evaluation.
#   dronesearch sweep configs/sweeps/paper/fig5_training.yaml --workers 2
name: fig5_training
description: "Fig. 5 (training curve, 5 seeds) and Fig. 6 (evaluation vs baselines), 3 drones, 3 targets"
base: ../../fast.yaml
overrides:
  world.n_drones: 3
  world.n_targets: 3
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, lawnmower]
