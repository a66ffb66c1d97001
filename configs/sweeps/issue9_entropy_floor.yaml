# Written when fast.yaml was ablations/fast_no_warmup.yaml (until 2026-12-18): "today's fast.yaml"
# below means that config; today's ramps the learning rate in.
# Issue 9, goal 2: the crash-locked drone. With today's configs/fast.yaml, three of eleven
# goal-2 trials (2 drones seed 1, 5 drones seed 2, 2 targets seed 1) trained one drone into a
# fixed path that ends in a wall, while the entropy weight and the learning rate decayed to 0
# (docs/REPRODUCTION.md "Goal 2 with today's fast.yaml").
# Hypothesis: a floor under the entropy weight (ent_coef_final > 0: the weight decays linearly
# from 0.0128 to the floor instead of to 0) keeps the crashing move from becoming certain, so
# the drone keeps trying the moves that do not crash. The failing trials first.
# Result (docs/REPRODUCTION.md "The crash-locked drone"): rejected. 2 drones seed 1 and 2
# targets seed 1 ran clean (98.2% and 99.4% of the sweep), but 5 drones seed 2 locked the
# same drone 3 as without the floor (2182.9, 0.89 crashes / episode, 0.94 per training
# episode over the last million world-steps), and the five seeds of the 3 x 3 point fell to 2643.1 +- 12.4 (2653.0, 2637.1,
# 2626.3, 2642.2, 2657.1; fast.yaml: 2653.6 +- 8.0). The lock forms in the first million
# world-steps, where the floor changes the entropy weight by under 5%, and once formed the
# floor does not undo it.
# Expected runtime on 2 cores (--workers 2): 4-6 minutes per trial of 2 or 3 drones and about
# 8 for 5 drones, two side by side.
#   dronesearch sweep configs/sweeps/issue9_entropy_floor.yaml --only 'n_drones=2__n_targets=3__*seed=1'
#   dronesearch sweep configs/sweeps/issue9_entropy_floor.yaml --only 'n_drones=3__n_targets=2__*seed=1'
#   dronesearch sweep configs/sweeps/issue9_entropy_floor.yaml --only 'n_drones=5__n_targets=3__*seed=2'
#   dronesearch sweep configs/sweeps/issue9_entropy_floor.yaml --workers 2 --only 'n_drones=3__n_targets=3__*'
name: issue9_entropy_floor
description: "fast.yaml with the entropy weight decaying to a floor, on the crash-locked trials"
base: ../ablations/fast_no_warmup.yaml
grid:
  world.n_drones: [2, 3, 5]
  world.n_targets: [2, 3]
  learner.ent_coef_final: [0.0032]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
