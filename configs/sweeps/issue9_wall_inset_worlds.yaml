# Issue 9: the inset variant's greedy teams catch up at 12 M world-steps on 64 worlds
# (issue9_wall_inset_budget.yaml), twice the updates of 6 M. Hypothesis: what they lack is
# samples, not updates: 128 worlds at 12 M world-steps make the same number of updates as 64
# worlds at 6 M (n_steps 32: 2930), each on twice the samples, and 128 worlds step 1.34x as
# many world-steps per second as 64 (`python`-level overhead per tick is shared by more
# worlds), so 12 M costs 1.5x the time of 6 M on 64 worlds, not 2x.
# Run on the inset's two worst greedy seeds at 6 M (1 and 2: 2566.3 / 2569.6).
# Result (docs/REPRODUCTION.md "Samples or updates?"): seed 1 greedy 2647.3 (sampled 2648.2),
# 99.6% finding every target but in 161 steps (the sweep: 114): safe, slow, below 2650.
# Seed 2 not run.
# Expected runtime on 2 cores (--workers 2): 2 trials of about 6-7 minutes side by side on
# the machine of docs/REPRODUCTION.md's tables (24 k world-steps/s for fast.yaml).
#   dronesearch sweep configs/sweeps/issue9_wall_inset_worlds.yaml --workers 2
name: issue9_wall_inset_worlds
description: "the wall-inset variant of fast.yaml on 128 worlds at 12 M world-steps"
base: ../ablations/fast_wall_inset.yaml
grid:
  train.n_worlds: [128]
overrides:
  train.total_steps: 12000000
seeds: [1, 2]
eval:
  episodes: 500
  policies: [learned, sweep]
