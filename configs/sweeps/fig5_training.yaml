# Fig. 5 and Fig. 6 of the paper: 3 drones, 3 targets, training over 5 seeds with the fast
# batched settings, then each trained team evaluated on 500 paired episodes against the
# baselines (Fig. 6: learned vs random vs collision-free; we add our sweep reference).
# Paper: training return near 2648 after ~400 episodes; evaluation 1388.36 (learned),
# -1314.72 (random), -247.56 (collision-free).
# Expected runtime on 2 cores (--workers 2): 5 trials x (600 s training + ~1 min evaluation)
# in 3 rounds, about 35 minutes.
#   dronesearch sweep configs/sweeps/fig5_training.yaml
name: fig5_training
description: "Fig. 5 (training curve, 5 seeds) and Fig. 6 (evaluation vs baselines), 3 drones, 3 targets"
# The figures in docs/REPRODUCTION.md were measured with fast.yaml as it was before the
# issue-9 study, kept as ablations/fast_untuned.yaml; a rerun with today's fast.yaml is pending.
base: ../ablations/fast_untuned.yaml
overrides:
  world.n_drones: 3
  world.n_targets: 3
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, sweep]
