# Written when fast.yaml was ablations/fast_no_warmup.yaml (until 2026-12-18): "today's fast.yaml"
# below means that config; today's ramps the learning rate in.
# Independent learners (the paper's DA2C: one model per drone) against parameter sharing
# (one model for all drones). 3 drones, 3 targets, fast settings, 500 evaluation episodes.
# This file trains the fast config of 2026-12-15 (ablations/fast_centre_probe.yaml; the
# independent arm is the same trials as seeds 0-2 of configs/sweeps/issue9_entropy_decay.yaml);
# sharing.yaml is the same comparison with today's fast.yaml.
# Result (docs/REPRODUCTION.md): independent 2638.9 +- 2.1 greedy, shared 2548.1 +- 80.0.
# Expected runtime on 2 cores (--workers 2): 6 trials of about 5 minutes, about 15 minutes.
#   dronesearch sweep configs/sweeps/sharing_centre_probe.yaml --workers 2
name: sharing_centre_probe
description: "Independent models per drone (DA2C) vs one shared model"
base: ../ablations/fast_centre_probe.yaml
grid:
  learner.sharing: [independent, shared]
overrides:
  world.n_drones: 3
  world.n_targets: 3
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, sweep]
