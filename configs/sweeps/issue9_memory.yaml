# Issue 9, "the coverage memory, done right": can a drone that knows where its own camera
# has not looked yet search closed-loop after its clock-keyed path ends? The `frontier`
# features (envs/observation.py) give the direction and distance to the nearest cell of its
# own 5 m coverage grid it has not swept, and the share it has swept: four numbers an MLP can
# use, where the 108-cell `coverage` grid was hard to use (docs/REPRODUCTION.md, features).
# Own memory only: no drone sees another's coverage (no communication).
# fast.yaml's settings and budget as they were then (6 M world-steps, a constant entropy
# weight: ablations/fast_time_only.yaml, whose features the grid replaces); compare each seed
# with the same seed of configs/sweeps/fast_5min.yaml (paper + time). 2 values x 2 seeds = 4 trials.
# Expected runtime on 2 cores (--workers 2): about 12-15 minutes.
#   dronesearch sweep configs/sweeps/issue9_memory.yaml --workers 2
name: issue9_memory
description: "fast.yaml with the frontier memory features, with and without the time left"
base: ../ablations/fast_time_only.yaml
grid:
  world.observation.features: [[paper, time, frontier], [paper, frontier]]
seeds: [0, 1]
eval:
  episodes: 500
  policies: [learned, sweep]
