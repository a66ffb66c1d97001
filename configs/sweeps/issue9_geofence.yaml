# Written when fast.yaml was ablations/fast_no_warmup.yaml (until 2026-12-18): "today's fast.yaml"
# below means that config; today's ramps the learning rate in.
# Issue 9, goal 2: the crash-locked drone. With today's configs/fast.yaml, three of eleven
# goal-2 trials (2 drones seed 1, 5 drones seed 2, 2 targets seed 1) trained one drone into a
# fixed path that ends in a wall (docs/REPRODUCTION.md "Goal 2 with today's fast.yaml").
# Hypothesis: the drone cannot unlearn it because a move that avoids the wall once only
# delays the crash by a step (its policy next to the wall still flies into it), so the
# advantage of avoiding it is a step's discount, not the 500 of the crash.
# A geofence (world.geofence_m, beyond the paper) refuses a move toward a wall nearer than
# 1.6 m (no move from there crosses a wall under the paper's noise) and the drone hovers
# instead. The learners are unchanged DA2C, but the world is not the paper's: a labelled
# variant, not the headline config.
# Result (docs/REPRODUCTION.md "The crash-locked drone"): 2 drones seed 1 scores 2657.6
# greedy in the fenced world, no crash, every target found in every episode (fast.yaml:
# 2136.0 in the paper's world); the scripted sweep, which plans its passes inside the fence,
# scores 2667.2 there (2666.6 in the paper's world). One trial: the world is not the paper's,
# so the test in the paper's world is the fence in training only (issue9_train_fence.yaml).
# Expected runtime on 2 cores (--workers 2): 4-6 minutes per trial of 2 or 3 drones and about
# 8 for 5 drones, two side by side.
#   dronesearch sweep configs/sweeps/issue9_geofence.yaml --only 'n_drones=2__n_targets=3__seed=1'
name: issue9_geofence
description: "fast.yaml in a world with a 1.6 m geofence, on the goal-2 grid points"
base: ../ablations/fast_no_warmup.yaml
grid:
  world.n_drones: [2, 3, 5]
  world.n_targets: [2, 3]
overrides:
  world.geofence_m: 1.6
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
