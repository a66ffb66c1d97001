# Issue 9 screening, step 1: parallel worlds x learning rate at 7 M world-steps, on seed 1 (the
# seed fast_untuned.yaml did worst on). Expected runtime on 2 cores: 4 trials of about 5 minutes.
#   dronesearch sweep configs/sweeps/issue9_worlds_lr.yaml
name: issue9_worlds_lr
description: "issue 9 screening: worlds x learning rate at a ~5 min budget, seed 1 (a bad seed)"
base: ../ablations/fast_untuned.yaml
grid:
  train.n_worlds: [128, 256]
  learner.learning_rate: [7.0e-4, 1.4e-3]
overrides:
  train.total_steps: 7000000
seeds: [1]
eval:
  episodes: 500
  policies: [learned, sweep]
