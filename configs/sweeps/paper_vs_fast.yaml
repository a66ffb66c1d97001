# The paper's exact Table I settings (configs/paper.yaml: one world, raw rewards, 500
# training episodes) against our batched settings (configs/fast.yaml: 64 worlds, rewards
# scaled by 0.01, a wall-time budget). Each config keeps its own budget; both are then
# evaluated on the same 500 paired episodes.
# Expected runtime on 2 cores (--workers 2): 6 trials; a fast trial is 600 s + ~1 min
# evaluation; a paper trial runs 500 episodes of one world (its time is measured by this
# sweep: see wall_time_s in the summary). Budget about 1.5 hours.
#   dronesearch sweep configs/sweeps/paper_vs_fast.yaml
name: paper_vs_fast
description: "Table I settings (paper.yaml) vs batched settings (fast.yaml), 3 drones, 3 targets"
grid:
  base: [../paper.yaml, ../fast.yaml]
overrides:
  world.n_drones: 3
  world.n_targets: 3
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, sweep]
