# Independent models per drone (DA2C) against one model shared by all drones, on
# ablations/no_lr_warmup.yaml (fast.yaml without its learning-rate ramp), 3 x 3, three seeds.
# Results: docs/results/parameter-sharing.md. Expected runtime on 2 cores: 6 trials of about 6
# minutes of training (two side by side: about 9) plus 2 minutes of evaluation, about 35 minutes.
#   dronesearch sweep configs/sweeps/comparisons/parameter_sharing.yaml --workers 2
name: parameter_sharing
description: "Independent models per drone (DA2C) vs one shared model"
base: ../../ablations/no_lr_warmup.yaml
grid:
  learner.sharing: [independent, shared]
overrides:
  world.n_drones: 3
  world.n_targets: 3
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, lawnmower]
