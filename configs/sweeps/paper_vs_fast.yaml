# The paper's exact Table I settings (configs/paper.yaml: one world, raw rewards, 500
# training episodes) against our batched settings as they were before issue 9
# (ablations/fast_untuned.yaml: 64 worlds, rewards scaled by 0.01, 12.5 M world-steps; as
# measured in docs/REPRODUCTION.md). Each config keeps its own budget; both are then
# evaluated on the same 500 paired episodes.
# One seed (session-sized). Expected runtime on 2 cores: about 12 minutes.
#   dronesearch sweep configs/sweeps/paper_vs_fast.yaml
name: paper_vs_fast
description: "Table I settings (paper.yaml) vs batched settings (fast.yaml), 3 drones, 3 targets"
grid:
  base: [../paper.yaml, ../ablations/fast_untuned.yaml]  # as measured in docs/REPRODUCTION.md
overrides:
  world.n_drones: 3
  world.n_targets: 3
seeds: [0]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, sweep]
