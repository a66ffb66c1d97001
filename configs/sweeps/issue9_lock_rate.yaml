# Written when fast.yaml was ablations/fast_no_warmup.yaml (until 2026-12-18): "fast.yaml" below
# means that config; today's ramps the learning rate in.
# Issue 9, goal 2: how often does fast.yaml train a crash-locked drone? Three of the 21
# goal-2 trials did (2 drones seed 1, 5 drones seed 2, 2 targets seed 1), none of the five
# 3 x 3 seeds. More seeds of the 2-drone point (seeds 0-2 are fig7_team_size.yaml's trials,
# the same config) say how often a seed locks there. A drone counts as locked when the greedy
# team crashes in most episodes.
# Result (docs/REPRODUCTION.md "How often fast.yaml locks a drone"; summary
# docs/goal2/crash_lock/lock_rate.csv): seeds 3-8 score 2643.9, 2650.4, 2658.3, 2650.4,
# 2662.0, 2647.2 greedy (99.2-99.8% of the sweep), no crash: one seed of nine locks here.
# Expected runtime on 2 cores (--workers 2): 4-5 minutes per trial, two side by side.
#   dronesearch sweep configs/sweeps/issue9_lock_rate.yaml --workers 2 --only 'n_drones=2__seed=[345678]'
name: issue9_lock_rate
description: "fast.yaml at 2 drones over more seeds: how often a drone crash-locks"
base: ../ablations/fast_no_warmup.yaml
grid:
  world.n_drones: [2]
overrides:
  world.n_targets: 3
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8]
eval:
  episodes: 500
  policies: [learned, sweep]
