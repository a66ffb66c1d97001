# Issue 9: the inset variant's greedy teams catch up at 12 M world-steps on 64 worlds
# (issue9_wall_inset_budget.yaml): twice the samples and twice the updates of 6 M. This
# sweep asks whether the updates are what they lack: n_steps 16 on 64 worlds makes twice
# the updates of fast_wall_inset.yaml (5860) from the same 6 M world-steps, each on half
# the samples (the companion issue9_wall_inset_worlds.yaml doubles the samples per update
# at the same number of updates). Run on the inset's two worst greedy seeds at 6 M (1 and 2:
# 2566.3 / 2569.6).
# Result (docs/REPRODUCTION.md "Samples or updates?"): greedy 2627.7 / 2612.5 (sampled
# 2617.4 / 2626.4), 99.2% / 97.0% finding every target, in 212 / 174 steps: no greedy gap,
# but slow searches; rejected.
# Expected runtime on 2 cores (--workers 2): 2 trials of about 4-5 minutes side by side on
# the machine of docs/REPRODUCTION.md's tables (24 k world-steps/s for fast.yaml).
#   dronesearch sweep configs/sweeps/issue9_wall_inset_updates.yaml --workers 2
name: issue9_wall_inset_updates
description: "the wall-inset variant of fast.yaml with n_steps 16 (twice the updates)"
base: ../ablations/fast_wall_inset.yaml
grid:
  learner.n_steps: [16]
seeds: [1, 2]
eval:
  episodes: 500
  policies: [learned, sweep]
