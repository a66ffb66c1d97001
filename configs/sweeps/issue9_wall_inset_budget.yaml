# Issue 9: where the inset variant's greedy teams loop, their policies are near ties late in
# an episode (docs/issue9_tail/margins.py): states that few training episodes reach.
# Hypothesis: with twice the budget (12 M world-steps, about 9 minutes, beyond the 5-minute
# goal) those states are trained enough that greedy play catches up with sampled play. Run
# on the two seeds whose greedy teams fell furthest behind (1 and 2: greedy 2566.3 / 2569.6,
# sampled 2651.5 / 2639.3 at 6 M).
# Result (docs/REPRODUCTION.md, "The budget is what the greedy teams lack"): confirmed on both
# seeds: greedy 2661.3 / 2657.0 (99.6% / 99.8% finding every target), 500-506 s of training;
# seeds 0 / 3 then 2657.6 / 2658.4: 2658.6 over seeds 0-3. Seed 4 does not follow: greedy
# 2557.0 (sampled 2644.3), so 2638.3 over the five seeds.
# Expected runtime on 2 cores (--workers 2): 2 trials of about 9-10 minutes, side by side.
#   dronesearch sweep configs/sweeps/issue9_wall_inset_budget.yaml --workers 2
name: issue9_wall_inset_budget
description: "the wall-inset variant of fast.yaml at 12 M world-steps"
base: ../ablations/fast_wall_inset.yaml
grid:
  train.total_steps: [12000000]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
