# Issue 9, goal 1's time: configs/fast.yaml, 3 drones x 3 targets, seeds 0-4, one trial at a
# time (--workers 1), so that each seed's training time is what a user training one seed on
# this machine waits, not that of two trials sharing its 2 cores.
# The same config and seeds as issue9_lr_warmup_3x3.yaml (fast.yaml is that sweep's config):
# on a machine of the same CPU level the runs, and so the evaluations, are the same.
# Result (docs/REPRODUCTION.md "Goal 1's five minutes, one seed at a time"; summary
# docs/issue9_tail/goal1_alone.csv): greedy 2650.1 +- 11.9 (2638.5, 2663.2, 2636.6, 2655.7,
# 2656.6), no crash, 286-294 s of training per seed on the AMD EPYC machine of the afternoon of
# 2026-12-18; the same runs as issue9_lr_warmup_3x3.yaml's (393-548 s there, two side by side
# on the morning's machine).
# Expected runtime on 2 cores (--workers 1): 5 trials of about 5 minutes, one after another.
#   dronesearch sweep configs/sweeps/goal1_alone.yaml --workers 1
name: goal1_alone
description: "fast.yaml at 3 x 3, seeds 0-4, one trial at a time (the training time alone)"
base: ../fast.yaml
grid:
  train.total_steps: [6000000]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
