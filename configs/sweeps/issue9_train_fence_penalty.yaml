# Written when fast.yaml was ablations/fast_no_warmup.yaml (until 2026-12-18): "fast.yaml" below
# means that config; today's ramps the learning rate in.
# Issue 9, goal 2: configs/variants/fast_train_fence.yaml undoes the crash-locked drone, but
# its 3 x 3 point falls to 2629.7 over five seeds (issue9_train_fence.yaml). In its first
# million world-steps a drone can pay the fence's 500 many times per episode (training
# returns down to -21,662), where a crash is paid once.
# Hypothesis: a smaller fence penalty still teaches the drones to keep off the walls, without
# the early storm of penalties. Seed 3 at 3 x 3 (the variant's worst, 2592.4) and 5 drones
# seed 2 (a crash-locked trial of fast.yaml) first.
# Result (docs/REPRODUCTION.md "The crash-locked drone"): the 3 x 3 point scores 2647.0 +-
# 16.7 over five seeds (2653.6, 2645.9, 2618.5, 2657.0, 2659.8; penalty 500: 2629.7 +- 23.7;
# fast.yaml: 2653.6 +- 8.0), just short of goal 1 (seed 2 below 2620). The crash-locked
# trials of fast.yaml stay unlocked, no crash: 2 drones seed 1 2651.8 (99.4% of the sweep),
# 2 targets seed 1 1756.8 (99.3%; run with `dronesearch train`, this grid has no n_targets),
# 5 drones seed 2 2561.6 (96.4%; penalty 500: 98.7%; fast.yaml: 82.6%, crash-locked).
# Expected runtime on 2 cores (--workers 2): 6 minutes per 3-drone trial, 9 for 5 drones.
#   dronesearch sweep configs/sweeps/issue9_train_fence_penalty.yaml --workers 2 --only 'n_drones=3__*seed=3' --only 'n_drones=5__*seed=2'
#   dronesearch sweep configs/sweeps/issue9_train_fence_penalty.yaml --workers 2 --only 'n_drones=3__*' --only 'n_drones=2__*seed=1'
name: issue9_train_fence_penalty
description: "the fence-in-training variant with a fence penalty of 50 instead of 500"
base: ../variants/fast_train_fence.yaml
grid:
  world.n_drones: [2, 3, 5]
  train.world.reward.geofence_penalty: [50.0]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
