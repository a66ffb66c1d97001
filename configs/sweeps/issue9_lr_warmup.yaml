# Written when fast.yaml was ablations/fast_no_warmup.yaml (until 2026-12-18): "fast.yaml" below
# means that config; today's ramps the learning rate in.
# Issue 9, goal 2: does ramping the learning rate in keep a drone from crash-locking?
# fast.yaml's lock forms within the first million world-steps (docs/REPRODUCTION.md "The
# crash-locked drone"), while the rate is at its largest and the critic knows nothing yet;
# about one seed in ten locks (3 of the 33 fast.yaml trials of goal 2 and of
# issue9_lock_rate.yaml). Here the rate rises linearly from 0 over the first 15% of the
# budget (0.9 M world-steps), then follows fast.yaml's decay: plain DA2C, only the schedule
# changes. The 2-drone point, where 1 of 9 fast.yaml seeds locked (issue9_lock_rate.yaml).
# A drone counts as locked when the greedy team crashes in most episodes.
# Result (docs/REPRODUCTION.md "Ramping the learning rate in"; summary
# docs/goal2/crash_lock/lr_warmup.csv): seeds 0-19, no lock (at most 0.002 crashes per
# episode), 2649.7 +- 12.0 greedy, 99.4% of the sweep, lowest seed 2622.5. Seeds 20-23 not run.
# Expected runtime on 2 cores (--workers 2): 4-5 minutes per trial, two side by side.
#   dronesearch sweep configs/sweeps/issue9_lr_warmup.yaml --workers 2 --only '*seed=[0-9]' --only '*seed=1[0-9]'
name: issue9_lr_warmup
description: "fast.yaml at 2 drones with the learning rate ramped in over 15% of the budget"
base: ../ablations/fast_no_warmup.yaml
grid:
  learner.learning_rate_warmup_fraction: [0.15]
overrides:
  world.n_drones: 2
  world.n_targets: 3
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23]
eval:
  episodes: 500
  policies: [learned, sweep]
