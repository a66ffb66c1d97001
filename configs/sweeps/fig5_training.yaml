# Fig. 5 and Fig. 6 of the paper: 3 drones, 3 targets, training over 5 seeds with the fast
# batched settings, then each trained team evaluated on 500 paired episodes against the
# baselines (Fig. 6: learned vs random vs collision-free; we add our sweep reference).
# Paper: training return near 2648 after ~400 episodes; evaluation 1388.36 (learned),
# -1314.72 (random), -247.56 (collision-free).
# Today's fast.yaml: the same config and seeds as configs/sweeps/issue9_lr_warmup_3x3.yaml,
# whose trials docs/REPRODUCTION.md reports (this file adds the baselines to the evaluation).
# From 2026-12-16 to 2026-12-18 fast.yaml was ablations/fast_no_warmup.yaml (the
# stagnation_steps=200 trials of issue9_stagnation_steps.yaml); before 2026-12-16,
# ablations/fast_centre_probe.yaml (issue9_entropy_decay.yaml).
# Expected runtime on 2 cores (--workers 2): 5 trials of about 7 minutes (+ ~2 min
# evaluation) in 3 rounds, about 27 minutes.
#   dronesearch sweep configs/sweeps/fig5_training.yaml --workers 2
name: fig5_training
description: "Fig. 5 (training curve, 5 seeds) and Fig. 6 (evaluation vs baselines), 3 drones, 3 targets"
base: ../fast.yaml
overrides:
  world.n_drones: 3
  world.n_targets: 3
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, sweep]
