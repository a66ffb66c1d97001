# Independent learners (the paper's DA2C: one model per drone) against parameter sharing
# (one model for all drones). 3 drones, 3 targets, fast settings, 500 evaluation episodes.
# Expected runtime on 2 cores (--workers 2): 6 trials x (600 s training + ~1 min
# evaluation) in 3 rounds, about 35 minutes.
#   dronesearch sweep configs/sweeps/sharing.yaml
name: sharing
description: "Independent models per drone (DA2C) vs one shared model"
# The figures in docs/REPRODUCTION.md were measured with fast.yaml as it was before the
# issue-9 study, kept as ablations/fast_untuned.yaml; a rerun with today's fast.yaml is pending.
base: ../ablations/fast_untuned.yaml
grid:
  learner.sharing: [independent, shared]
overrides:
  world.n_drones: 3
  world.n_targets: 3
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, wall_avoiding]
