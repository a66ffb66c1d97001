# Issue 9, goal 1 beside the lock lead of issue9_lr_warmup.yaml: fast.yaml with the learning
# rate ramped in over the first 15% of the budget, at the 3 x 3 point over goal 1's five
# seeds (fast.yaml: 2653.6 +- 8.0 greedy, issue9_stagnation_steps.yaml). Does the warm-up
# cost the headline?
# Result (docs/REPRODUCTION.md "Ramping the learning rate in"; summary
# docs/goal2/crash_lock/lr_warmup_3x3.csv): 2650.1 +- 11.9 greedy, every seed 2636.6-2663.2,
# no crash: goal 1's quality, just (fast.yaml, on another machine: 2653.6 +- 8.0).
# Expected runtime on 2 cores (--workers 2): 7 minutes per trial, two side by side (393-403 s
# of training on the AMD EPYC machine of 2026-12-18).
#   dronesearch sweep configs/sweeps/issue9_lr_warmup_3x3.yaml --workers 2
name: issue9_lr_warmup_3x3
description: "fast.yaml (3 x 3) with the learning rate ramped in over 15% of the budget"
base: ../ablations/fast_no_warmup.yaml
grid:
  learner.learning_rate_warmup_fraction: [0.15]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
