# What makes fast.yaml learn: fast.yaml itself and, per row, fast.yaml minus one ingredient
# (configs/ablations/*.yaml, each `base: ../fast.yaml` plus one change); 3 drones x 3 targets,
# five seeds, each team evaluated greedily on 500 paired episodes beside the lawnmower. Table:
# docs/results/what-makes-it-learn.md. Expected runtime on 2 cores: 35 trials of about 6 minutes
# of training (two side by side: about 9) plus 2 minutes of evaluation, about 3 hours.
#   dronesearch sweep configs/sweeps/ablations/fast_ingredients.yaml --workers 2
name: fast_ingredients
description: "fast.yaml minus one ingredient per row, 3 x 3, five seeds"
grid:
  base:
    - ../../fast.yaml
    - ../../ablations/no_frontier.yaml
    - ../../ablations/no_stagnation.yaml
    - ../../ablations/centre_probe.yaml
    - ../../ablations/no_lr_warmup.yaml
    - ../../ablations/constant_entropy.yaml
    - ../../ablations/raw_rewards.yaml
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, lawnmower]
