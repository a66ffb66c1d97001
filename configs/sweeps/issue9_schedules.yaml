# Issue 9 screening, step 2: linear learning-rate and entropy decay (to 0), worlds x learning
# rate, seeds 1 and 4.
# Expected runtime on 2 cores (--workers 2): 8 trials of about 5 minutes, in 4 rounds.
#   dronesearch sweep configs/sweeps/issue9_schedules.yaml --workers 2
name: issue9_schedules
description: "issue 9 screening: linear lr and entropy decay, worlds x learning rate, bad seeds 1 and 4"
base: ../ablations/fast_untuned.yaml
grid:
  train.n_worlds: [128, 256]
  learner.learning_rate: [1.4e-3, 2.8e-3]
overrides:
  train.total_steps: 7000000
  learner.learning_rate_schedule: linear
  learner.ent_coef_final: 0.0
seeds: [1, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
