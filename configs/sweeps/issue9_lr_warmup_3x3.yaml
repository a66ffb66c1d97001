# Issue 9, goal 1 beside the lock lead of issue9_lr_warmup.yaml: fast.yaml with the learning
# rate ramped in over the first 15% of the budget, at the 3 x 3 point over goal 1's five
# seeds (fast.yaml: 2653.6 +- 8.0 greedy, issue9_stagnation_steps.yaml). Does the warm-up
# cost the headline? Not run yet (2026-12-18): the next step if the warm-up keeps locks away.
# Expected runtime on 2 cores (--workers 2): 6-8 minutes per trial, two side by side.
#   dronesearch sweep configs/sweeps/issue9_lr_warmup_3x3.yaml --workers 2
name: issue9_lr_warmup_3x3
description: "fast.yaml (3 x 3) with the learning rate ramped in over 15% of the budget"
base: ../fast.yaml
grid:
  learner.learning_rate_warmup_fraction: [0.15]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
