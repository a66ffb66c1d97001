# Fig. 7 of the paper: team sizes 2 to 6 drones, 3 targets, each team trained with
# configs/fast.yaml (6 M world-steps for 2 and 3 drones, then 2 M per drone: 8 M, 10 M, 12 M
# for 4, 5, 6; train.total_steps_by_team_size) and evaluated on 500 paired episodes (paper:
# 5 drones reach 1827; no gain past 5). Issue 9, goal 2 asks for every team size within 2% of
# the scripted sweep, mean over 3 seeds. fig7_team_size_no_warmup.yaml and
# fig7_team_size_centre_probe.yaml are the same with the fast configs before 2026-12-18 and
# 2026-12-16. Its learned teams are the trials of issue9_lr_warmup.yaml (2 drones, seeds 0-2),
# issue9_lr_warmup_3x3.yaml (3 drones) and issue9_team_budget.yaml (4-6 drones), whose headers
# have the results (the same configs and seeds; this file adds the baselines).
# Expected runtime on 2 cores (--workers 2): 15 trials of 5-30 minutes, about 2 hours;
# `--only '*seed=0'` runs one seed of each in about 45 minutes.
#   dronesearch sweep configs/sweeps/fig7_team_size.yaml --workers 2
name: fig7_team_size
description: "Fig. 7: team size 2..6 drones, 3 targets, 500 evaluation episodes"
base: ../fast.yaml
grid:
  world.n_drones: [2, 3, 4, 5, 6]
overrides:
  world.n_targets: 3
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, sweep]
