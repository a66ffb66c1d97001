# Issue 9: the control of issue9_stagnation.yaml: the `stagnation` feature on fast.yaml
# itself (centre probes, no inset), to tell the feature's share from the inset memory's.
# fast.yaml's greedy seeds score 2633.3-2641.2 (seed 1: 2641.2).
# Expected runtime on 2 cores (--workers 2): 5 trials of about 4-5 minutes, two side by side,
# on the machine of docs/REPRODUCTION.md's tables (24 k world-steps/s for fast.yaml).
#   dronesearch sweep configs/sweeps/issue9_stagnation_centre.yaml --workers 2
name: issue9_stagnation_centre
description: "fast.yaml with the stagnation feature (centre probes)"
base: ../ablations/fast_centre_probe.yaml
grid:
  world.observation.features: [[paper, time, frontier, stagnation]]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
