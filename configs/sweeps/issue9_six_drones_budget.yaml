# Issue 9, goal 2: with fast.yaml's 6 M world-steps the 6-drone team ends at 96.6% of the
# scripted sweep over 3 seeds (2565.5 +- 41.6,
# configs/sweeps/fig7_team_size_centre_probe.yaml), the only team size short of 98%. Each
# drone's model sees as many samples per world-step at
# every team size, but a larger team has more to coordinate. Hypothesis: the 6-drone team is
# short of budget, not of representation: 1.5x the world-steps (9 M) closes the gap.
# Result (docs/REPRODUCTION.md, Fig. 7): 2619.3, 2175.6 (a drone lost out of the area in 87%
# of episodes), 2571.6; mean 2455.5 +- 243.6 against 2565.5 +- 41.6 at 6 M: rejected.
# Expected runtime on 2 cores (--workers 2): 3 trials of 11-12 minutes, about 24 minutes.
#   dronesearch sweep configs/sweeps/issue9_six_drones_budget.yaml --workers 2
name: issue9_six_drones_budget
description: "6 drones, 3 targets: fast.yaml with 1.5x its budget (9 M world-steps)"
base: ../ablations/fast_centre_probe.yaml
overrides:
  world.n_drones: 6
  world.n_targets: 3
grid:
  train.total_steps: [9000000]
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, sweep]
