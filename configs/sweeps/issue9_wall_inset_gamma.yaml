# Issue 9: the inset wall probe's sampled teams find every target in 99.3% of episodes but
# take longer (146-166 steps against 125-155); a longer horizon cut fast.yaml's misses
# (issue9_gamma_frontier.yaml: gamma 0.995, 2639.3 over five seeds, two seeds above 2649).
# Hypothesis: the two together, the memory that sends drones back and the horizon that
# values a late find, lift the greedy teams too.
# Result (docs/REPRODUCTION.md): rejected; seeds 0 / 1 greedy 2585.7 / 2479.9, sampled
# 2622.6 / 2635.7 (the inset alone: greedy 2652.8 / 2566.3, sampled 2646.9 / 2651.5).
# Expected runtime on 2 cores (--workers 2): 2 trials of about 5 minutes per pair.
#   dronesearch sweep configs/sweeps/issue9_wall_inset_gamma.yaml --workers 2
name: issue9_wall_inset_gamma
description: "the wall-inset variant of fast.yaml with gamma 0.995"
base: ../ablations/fast_wall_inset.yaml
grid:
  learner.gamma: [0.995]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
