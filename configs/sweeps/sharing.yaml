# Written when fast.yaml was ablations/fast_no_warmup.yaml (until 2026-12-18): "today's fast.yaml"
# below means that config; today's ramps the learning rate in.
# Independent learners (the paper's DA2C: one model per drone) against parameter sharing
# (one model for all drones), both with today's configs/fast.yaml: 3 drones, 3 targets, 6 M
# world-steps, 500 evaluation episodes. The independent arm trains the same runs as seeds 0-2
# of configs/sweeps/issue9_stagnation_steps.yaml --only 'stagnation_steps=200__*';
# `--only 'sharing=shared*'` runs the shared arm alone. sharing_centre_probe.yaml is the same
# comparison with the fast config of 2026-12-15.
# Result (docs/REPRODUCTION.md "Beyond the paper: independent learners against parameter
# sharing"; docs/sharing/fast/summary.csv): shared 2640.7 +- 0.7 greedy over seeds 0-2
# (2640.5, 2640.0, 2641.5; 193 steps to find all), independent 2655.7 +- 5.8 (135 steps).
# Expected runtime on 2 cores (--workers 2): 6 trials of about 5 minutes on the machine of
# docs/REPRODUCTION.md's tables (about 15 minutes on a 3x slower one), 15-45 minutes in all.
#   dronesearch sweep configs/sweeps/sharing.yaml --workers 2
name: sharing
description: "Independent models per drone (DA2C) vs one shared model"
base: ../ablations/fast_no_warmup.yaml
grid:
  learner.sharing: [independent, shared]
overrides:
  world.n_drones: 3
  world.n_targets: 3
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, sweep]
