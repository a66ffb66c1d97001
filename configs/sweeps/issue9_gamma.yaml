# Issue 9 screening, step 3: a longer horizon (gamma), after seeing greedy teams leave part of
# the area unswept and then hover.
# Expected runtime on 2 cores (--workers 2): 4 trials of about 5 minutes, in 2 rounds.
#   dronesearch sweep configs/sweeps/issue9_gamma.yaml --workers 2
name: issue9_gamma
description: "issue 9: longer horizon (gamma) after seeing greedy teams leave gaps then hover; 128 worlds, lr 1.4e-3"
base: ../ablations/fast_untuned.yaml
grid:
  learner.gamma: [0.995, 0.998]
overrides:
  train.total_steps: 7000000
  train.n_worlds: 128
  learner.learning_rate: 1.4e-3
seeds: [1, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
