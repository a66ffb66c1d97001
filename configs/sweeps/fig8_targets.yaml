# Fig. 8 of the paper: 3 drones, 2 to 6 targets, each team trained with configs/fast.yaml
# (6 M world-steps) and evaluated on 500 paired episodes (paper: the return grows nearly
# linearly with the number of targets). Issue 9, goal 2 asks for every target count within
# 2% of the scripted sweep, mean over 3 seeds. fig8_targets_no_warmup.yaml and
# fig8_targets_centre_probe.yaml are the same with the fast configs before 2026-12-18 and
# 2026-12-16. Its learned teams are the trials of issue9_lr_warmup_goal2.yaml, whose header
# has the result (the same configs and seeds; this file adds the baselines).
# Expected runtime on 2 cores (--workers 2): 15 trials of about 5 minutes, about 40 minutes;
# `--only '*seed=0'` runs one seed of each.
#   dronesearch sweep configs/sweeps/fig8_targets.yaml --workers 2
name: fig8_targets
description: "Fig. 8: 3 drones, 2..6 targets, 500 evaluation episodes"
base: ../fast.yaml
grid:
  world.n_targets: [2, 3, 4, 5, 6]
overrides:
  world.n_drones: 3
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, sweep]
