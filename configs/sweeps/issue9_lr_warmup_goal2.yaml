# Issue 9, goal 2 with the lock lead of issue9_lr_warmup.yaml: ablations/fast_no_warmup.yaml
# (fast.yaml until 2026-12-18) with the learning rate ramped in over the first 15% of the budget
# (plain DA2C, only the schedule changes), at every team size 2-6 with 3 targets and every target
# count 2-6 with 3 drones, three seeds, as configs/sweeps/fig7_team_size.yaml and
# fig8_targets.yaml do for fast.yaml. The 3 x 3 point is issue9_lr_warmup_3x3.yaml and the 2-drone
# point is seeds 0-2 of issue9_lr_warmup.yaml (the same configs and seeds, so the same runs); the
# grid is a cross, so run it with --only.
# Result (docs/REPRODUCTION.md "Ramping the learning rate in"; summaries
# docs/goal2/crash_lock/lr_warmup_goal2.csv and lr_warmup_goal2_sampled.csv): no drone locks
# (at most 0.006 crashes per episode). Learned / sweep, greedy: 99.3%, 99.3%, 96.6%, 97.3%,
# 98.1% for 2-6 drones and 98.9%, 99.3%, 98.9%, 99.3%, 99.6% for 2-6 targets; sampling the
# actions on the same episodes: 99.5%, 99.3%, 99.5%, 99.6%, 99.4% and 98.9%, 99.3%, 98.9%,
# 99.5%, 99.6%. This config became configs/fast.yaml.
# Expected runtime on 2 cores (--workers 2): 5 minutes per trial of 2 drones, 6-8 for 3 drones,
# 8-13 for 4-6 drones, two side by side: about 85 minutes for the 21 new trials.
#   dronesearch sweep configs/sweeps/issue9_lr_warmup_goal2.yaml --workers 2 \
#     --only 'n_drones=[456]__n_targets=3__*' --only 'n_drones=3__n_targets=[2456]__*'
name: issue9_lr_warmup_goal2
description: "goal 2's grid with fast.yaml and the learning rate ramped in over 15% of the budget"
base: ../ablations/fast_no_warmup.yaml
grid:
  world.n_drones: [2, 3, 4, 5, 6]
  world.n_targets: [2, 3, 4, 5, 6]
overrides:
  learner.learning_rate_warmup_fraction: 0.15
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, sweep]
