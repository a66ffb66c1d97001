# Issue 9: the control for configs/sweeps/issue9_wall_inset_lr_floor.yaml: fast.yaml's
# learning rate decaying to 20% of its initial value instead of 0, centre probes as today.
# Result (docs/REPRODUCTION.md): rejected; seeds 0 / 1 2618.1 / 2357.6 against 2637.3 /
# 2641.2. Seeds 2-4 not run.
# Expected runtime on 2 cores (--workers 2): 2 trials of about 5 minutes per pair of seeds.
#   dronesearch sweep configs/sweeps/issue9_lr_floor.yaml --workers 2
name: issue9_lr_floor
description: "fast.yaml with the learning rate decaying to 20% of its initial value"
base: ../ablations/fast_centre_probe.yaml
grid:
  learner.learning_rate_final_fraction: [0.2]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
