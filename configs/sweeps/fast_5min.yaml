# Written when fast.yaml was ablations/fast_centre_probe.yaml (until 2026-12-16): "today's" below
# means that config.
# Issue 9, goal 1, the ablation: study settings + the frontier features
# (ablations/fast_constant_entropy.yaml; today's fast.yaml adds an entropy decay, its five
# seeds are configs/sweeps/issue9_entropy_decay.yaml), the same without the frontier features
# (ablations/fast_time_only.yaml) and the fast config of before the study
# (ablations/fast_untuned.yaml), all at the same 6 M world-step budget (under
# 5 minutes of training each), 3 drones x 3 targets, five seeds, each evaluated greedily on
# 500 paired episodes (eval seed 12345) beside the baselines.
# Expected runtime on 2 cores (--workers 2): 15 trials in 8 rounds of about 7.5 minutes.
#   dronesearch sweep configs/sweeps/fast_5min.yaml --workers 2
name: fast_5min
description: "frontier vs without frontier vs untuned, 6 M world-steps each, 5 seeds, greedy eval on 500 episodes"
grid:
  base: [../ablations/fast_constant_entropy.yaml, ../ablations/fast_time_only.yaml, ../ablations/fast_untuned.yaml]
overrides:
  train.total_steps: 6000000
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, wall_avoiding_safe, sweep]
