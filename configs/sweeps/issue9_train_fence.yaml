# Written when fast.yaml was ablations/fast_no_warmup.yaml (until 2026-12-18): "today's fast.yaml"
# below means that config; today's ramps the learning rate in.
# Issue 9, goal 2: the crash-locked drone (docs/REPRODUCTION.md "Goal 2 with today's
# fast.yaml"). configs/variants/fast_train_fence.yaml trains in a fenced world where a move
# into the fence costs a crash's 500 but the drone flies on, and is evaluated in the paper's
# world. The failing trials of fast.yaml first (2 drones seed 1, 2 targets seed 1, 5 drones
# seed 2), then the five seeds of the 3 x 3 point (goal 1).
# Result (docs/REPRODUCTION.md "The crash-locked drone"): all three failing trials are undone,
# in the paper's world with no crash: 2647.9 (99.3% of the sweep), 1744.4 (98.6%), 2624.1
# (98.7%; fast.yaml: 80.1%, 77.0%, 82.6%). The 3 x 3 point falls to 2629.7 +- 23.7 over five
# seeds (2647.3, 2625.0, 2652.4, 2592.4, 2631.4), below goal 1: a labelled variant, not
# fast.yaml. Summaries: docs/goal2/crash_lock/train_fence.csv.
# Expected runtime on 2 cores (--workers 2): 4-6 minutes per trial of 2 or 3 drones and about
# 8 for 5 drones, two side by side.
#   dronesearch sweep configs/sweeps/issue9_train_fence.yaml --workers 2 --only 'n_drones=2__n_targets=3__seed=1' --only 'n_drones=3__n_targets=2__seed=1' --only 'n_drones=5__n_targets=3__seed=2'
#   dronesearch sweep configs/sweeps/issue9_train_fence.yaml --workers 2 --only 'n_drones=3__n_targets=3__*'
name: issue9_train_fence
description: "fast.yaml trained with a fence that charges a crash's penalty, evaluated without it"
base: ../variants/fast_train_fence.yaml
grid:
  world.n_drones: [2, 3, 5]
  world.n_targets: [2, 3]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
