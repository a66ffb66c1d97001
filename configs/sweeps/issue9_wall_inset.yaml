# Issue 9: in every missed episode of fast.yaml's seed 0 (analysis of 500 greedy episodes), no
# drone's own memory is complete (34-79% swept) and the drones wander in small loops for
# hundreds of steps: their `frontier` points at cells their teammates swept, where nothing is
# left to find, and the missed target sits in a wall strip of a cell the memory counts as
# swept. Hypothesis: probing each edge cell at a point 1-1.5 m inside the wall (not on it,
# where pointing a drone made it fly out at a corner) and pointing the frontier at that probe
# keeps the strips on a drone's own frontier until its camera has seen them.
# fast.yaml plus the inset wall probe (compared with fast.yaml's 2637.3, 2641.2, ... per seed).
# Result (docs/REPRODUCTION.md "Why the drones do not go back"): 1 m, five seeds: greedy
# 2588.0, sampled 2645.7; 1.5 m, seeds 0 and 1 only (2602.0, 2646.3).
# Expected runtime on 2 cores (--workers 2): 10 trials of about 5 minutes, about 25 minutes
# (`--only '*inset_m=1__*'` for the 1 m arm).
#   dronesearch sweep configs/sweeps/issue9_wall_inset.yaml --workers 2
name: issue9_wall_inset
description: "fast.yaml with edge cells probed 1-1.5 m inside the wall, frontier at the probe"
base: ../ablations/fast_centre_probe.yaml
grid:
  world.observation.coverage_probe: [wall]
  world.observation.frontier_target: [probe]
  world.observation.coverage_wall_inset_m: [1.0, 1.5]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
