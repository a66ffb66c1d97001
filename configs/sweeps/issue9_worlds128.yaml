# Issue 9, goal 1's 5 minutes: fast.yaml on 128 parallel worlds with rollouts of 16 steps
# instead of 64 worlds x 32 steps. Each update still sees 2048 samples per drone and the
# budget still makes 2930 updates; what changes is that a tick steps twice the worlds (the
# Python overhead of a tick, the world's and the forward pass's, is shared by twice as many)
# and GAE bootstraps every 16 steps instead of 32. Alone on the AMD EPYC machine of
# 2026-12-18, 1.02 M world-steps of fast.yaml: 19.7 k world-steps/s on 64 x 32, 21.5 k on
# 128 x 16. Does it keep goal 1's quality (fast.yaml: 2650.1 +- 11.9 greedy over seeds 0-4)?
# Result (docs/REPRODUCTION.md "Goal 1's five minutes"; summary docs/issue9_tail/issue9_worlds128.csv):
# greedy 2625.6 +- 20.5 (2633.6, 2653.7, 2621.2, 2622.1, 2597.4), 97.4% of episodes finding every
# target, no crash, 237-270 s of training two side by side: faster, but 24.5 below 64 x 32 and
# seed 4 under 2620. Not kept.
# Expected runtime on 2 cores (--workers 2): 3 rounds of about 5 minutes.
#   dronesearch sweep configs/sweeps/issue9_worlds128.yaml --workers 2
name: issue9_worlds128
description: "fast.yaml on 128 worlds x 16-step rollouts (same samples per update, same updates)"
base: ../fast.yaml
grid:
  train.n_worlds: [128]
overrides:
  learner.n_steps: 16
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
