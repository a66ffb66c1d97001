# Fig. 8 of the paper: 3 drones searching for 2 to 6 targets, each trained with the fast
# settings and evaluated on 500 paired episodes (paper: return nearly linear in the number
# of targets). The paper does not say how many seeds. Session-sized: one seed and 5 M world-steps per
# trial (about half of fast.yaml's budget); for a fuller run use seeds [0, 1, 2] and drop the
# total_steps override. Expected runtime on 2 cores (--workers 2): about 30 minutes (more drones make
# each world-step slower).
#   dronesearch sweep configs/sweeps/fig8_targets.yaml
name: fig8_targets
description: "Fig. 8: 3 drones, 2..6 targets, 500 evaluation episodes"
# The figures in docs/REPRODUCTION.md were measured with fast.yaml as it was before the
# issue-9 study, kept as ablations/fast_untuned.yaml; a rerun with today's fast.yaml is pending.
base: ../ablations/fast_untuned.yaml
grid:
  world.n_targets: [2, 3, 4, 5, 6]
overrides:
  train.total_steps: 5000000
  world.n_drones: 3
seeds: [0]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, sweep]
