# Fig. 7 of the paper (team sizes 2 to 6 drones, 3 targets) with ablations/fast_no_warmup.yaml,
# fast.yaml until 2026-12-18 (without the learning-rate ramp): the tables of
# docs/REPRODUCTION.md's "Goal 2 with fast.yaml before the ramp" were measured with it (as
# fig7_team_size.yaml, under that name). Its 6 M world-step budget for every team size; 500
# paired evaluation episodes (paper: 5 drones reach 1827; no gain past 5).
# Expected runtime on 2 cores (--workers 2): 15 trials of 5-9 minutes, about 60 minutes;
# `--only '*seed=0'` runs one seed of each in about 20.
#   dronesearch sweep configs/sweeps/fig7_team_size_no_warmup.yaml --workers 2
name: fig7_team_size_no_warmup
description: "Fig. 7: team size 2..6 drones, 3 targets, 500 evaluation episodes"
base: ../ablations/fast_no_warmup.yaml
grid:
  world.n_drones: [2, 3, 4, 5, 6]
overrides:
  world.n_targets: 3
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, sweep]
