# Written when fast.yaml was ablations/fast_centre_probe.yaml (until 2026-12-16): "today's" below
# means that config.
# Issue 9: the control for configs/sweeps/issue9_wall_inset_budget.yaml: today's fast.yaml
# (centre probes) at twice the budget (12 M world-steps, about 9 minutes, beyond the
# 5-minute goal), on the same seeds.
# Result (docs/REPRODUCTION.md): no gain; seeds 1 / 2 greedy 2580.0 (0.056 crashes / ep.) /
# 2639.6, against 2641.2 / 2638.3 at 6 M.
# Expected runtime on 2 cores (--workers 2): 2 trials of about 9-10 minutes, side by side.
#   dronesearch sweep configs/sweeps/issue9_budget.yaml --workers 2
name: issue9_budget
description: "fast.yaml at 12 M world-steps"
base: ../ablations/fast_centre_probe.yaml
grid:
  train.total_steps: [12000000]
seeds: [1, 2]
eval:
  episodes: 500
  policies: [learned, sweep]
