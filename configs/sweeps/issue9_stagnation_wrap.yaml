# Issue 9, goal 2 greedy: at 4 and 5 drones fast.yaml's weakest greedy seeds miss a target in
# 5-10% of episodes (96.6% and 97.3% of the sweep; sampled 99.5% and 99.6%). In 67 of the 68
# greedy misses of its 4-6-drone trials some drone is parked: it only turns its camera, its
# own memory 17-41% swept (`python docs/issue9_tail/loops.py RUN --worlds 200 --show 0`). The
# reward for a target is shared, a turn costs what a move does, so a drone that has swept its
# part loses nothing by stopping while the others find the rest; sampled, it drifts on and
# the team finds the last target, greedy it turns for ever. Its `stagnation` value has
# saturated at 1, so its observation repeats. Hypothesis: wrapped round instead
# (`observation.stagnation_wrap: true`, the count modulo 200), the value keeps changing and
# a parked greedy drone sees again what an active one sees after a new cell, and moves.
# The grid: 2-6 drones, seeds 0-2 (against fast.yaml's issue9_lr_warmup_goal2.yaml), and 3 x 3
# over seeds 0-4 (against goal 1's goal1_alone.yaml); the same config otherwise. The target
# counts are issue9_stagnation_wrap_targets.yaml.
# Result (docs/REPRODUCTION.md "Why greedy teams miss a target: parked drones"; summary
# docs/goal2/stagnation_wrap/stagnation_wrap.csv): learned / sweep greedy at 2-6 drones 99.0%,
# 98.7%, 98.5%, 98.6%, 97.3% (fast.yaml: 99.3%, 99.3%, 96.6%, 97.3%, 98.1%): 4 and 5 drones
# within 2%, 6 drones not; at 3 x 3 2638.6 +- 28.9 over seeds 0-4, seed 1 at 2587.8: goal 1
# missed, so not fast.yaml.
# Expected runtime on 2 cores (--workers 2): 5-8 minutes per trial, two side by side.
#   dronesearch sweep configs/sweeps/issue9_stagnation_wrap.yaml --workers 2 \
#     --only 'n_drones=[2456]__seed=[012]' --only 'n_drones=3__*'
name: issue9_stagnation_wrap
description: "fast.yaml with the stagnation count wrapped round instead of saturating"
base: ../fast.yaml
grid:
  world.n_drones: [2, 3, 4, 5, 6]
overrides:
  world.observation.stagnation_wrap: true
  # Measured with 6 M world-steps at every team size, before fast.yaml's budget by team size.
  train.total_steps_by_team_size: {}
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
