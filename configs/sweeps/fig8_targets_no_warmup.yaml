# Fig. 8 of the paper (3 drones, 2 to 6 targets) with ablations/fast_no_warmup.yaml, fast.yaml
# until 2026-12-18 (without the learning-rate ramp): the tables of docs/REPRODUCTION.md's
# "Goal 2 with fast.yaml before the ramp" were measured with it (as fig8_targets.yaml, under
# that name). 6 M world-steps; 500 paired evaluation episodes (paper: the return grows nearly
# linearly with the number of targets).
# Expected runtime on 2 cores (--workers 2): 15 trials of about 5 minutes, about 40 minutes;
# `--only '*seed=0'` runs one seed of each.
#   dronesearch sweep configs/sweeps/fig8_targets_no_warmup.yaml --workers 2
name: fig8_targets_no_warmup
description: "Fig. 8: 3 drones, 2..6 targets, 500 evaluation episodes"
base: ../ablations/fast_no_warmup.yaml
grid:
  world.n_targets: [2, 3, 4, 5, 6]
overrides:
  world.n_drones: 3
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, sweep]
