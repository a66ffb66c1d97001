# Issue 9, goal 2 with configs/sweeps/issue9_stagnation_wrap.yaml's change (the `stagnation`
# count wrapped round instead of saturating at 1) at the target counts 2, 4, 5 and 6 with
# 3 drones, three seeds; the 3-target point is seeds 0-2 of issue9_stagnation_wrap.yaml
# (the same config and seeds).
# Expected runtime on 2 cores (--workers 2): 12 trials of about 6 minutes, two side by side.
#   dronesearch sweep configs/sweeps/issue9_stagnation_wrap_targets.yaml --workers 2
name: issue9_stagnation_wrap_targets
description: "fast.yaml with the stagnation count wrapped round, 3 drones, 2-6 targets"
base: ../fast.yaml
grid:
  world.n_targets: [2, 4, 5, 6]
overrides:
  world.observation.stagnation_wrap: true
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, sweep]
