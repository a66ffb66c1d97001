# Issue 9: where greedy teams miss a target they go round the same loop for hundreds of
# steps (docs/issue9_tail/loops.py), in near ties (margins.py), and the inset variant's seed 4
# still does at 12 M world-steps (greedy 2557.0 against sampled 2644.3). A deterministic
# policy whose observation repeats cannot leave a loop. Hypothesis: the `stagnation` feature
# (steps since the drone's own memory last gained a cell, / 100, capped at 1) changes what a
# looping drone sees, so greedy play can learn to leave; own memory only, so still DA2C.
# The inset variant plus the feature, first on the inset's worst greedy seeds at 6 M (1 and
# 2: 2566.3 / 2569.6), then on all five (= configs/fast.yaml with `stagnation_steps: 100`).
# Result (docs/REPRODUCTION.md "A way out of the loop"): greedy 2651.9, 2646.3, 2655.0,
# 2648.8, 2644.9 (seeds 0-4): 2649.4 +- 4.1, 98.6-99.6% of episodes finding every target,
# at most 0.004 crashes per episode; the inset variant alone: 2588.0.
# Seeds 5 and 6 (`--only '*seed=[56]'`): 2642.5, 2651.8; seeds 0-6: 2648.7 +- 4.4.
# Expected runtime on 2 cores (--workers 2): 7 trials of about 4-5 minutes, two side by side,
# on the machine of docs/REPRODUCTION.md's tables (24 k world-steps/s for fast.yaml).
#   dronesearch sweep configs/sweeps/issue9_stagnation.yaml --workers 2
name: issue9_stagnation
description: "the wall-inset variant of fast.yaml with the stagnation feature"
base: ../ablations/fast_wall_inset.yaml
grid:
  world.observation.features: [[paper, time, frontier, stagnation]]
seeds: [0, 1, 2, 3, 4, 5, 6]
eval:
  episodes: 500
  policies: [learned, sweep]
