# The paper's exact Table I settings (configs/paper.yaml: one world, raw rewards, 500
# training episodes) against our batched settings (configs/fast.yaml: 64 worlds, rewards
# scaled by 0.01, a wall-time budget). Each config keeps its own budget; both are then
# evaluated on the same 500 paired episodes.
# Expected runtime on 2 cores (--workers 2): 6 trials in 3 rounds. A fast trial is 600 s
# + ~1 min evaluation; a paper trial runs 500 episodes of one world at roughly 600
# world-steps/s (measured roughly on a busy machine), 150k-450k world-steps depending on
# how long its episodes last: about 5-13 minutes. In all about 40 minutes.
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
