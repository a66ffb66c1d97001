# The centre-probe arm was `base=fast__*` in docs/issue9_tail/issue9_entropy_early.csv, when it was
# fast.yaml; it is the same config under its new name, `base=fast_centre_probe__*`.
# Issue 9: greedy play falls behind sampled play where training never plays greedily. With
# the entropy weight reaching 0 only at the end of the run, when the learning rate reaches 0
# too, the policies end with 0.7-0.9 nats of entropy (of ln 6 = 1.79); an entropy penalty
# (issue9_sharpen.yaml) and a learning-rate floor (issue9_lr_floor.yaml) did not sharpen them.
# Hypothesis: the entropy weight reaching 0 at 60% of the budget leaves 40% of the run to
# sharpen each policy on its own gradient, so that greedy play is the policy trained; on
# fast.yaml and on its inset-wall-probe variant (whose sampled teams are the better ones).
# Result (docs/REPRODUCTION.md): rejected; fast.yaml 2629.0 / 2521.9 (seeds 0 / 1), the inset
# variant 2620.4 / 2228.1 (0.87 crashes / ep.).
# Expected runtime on 2 cores (--workers 2): 2 trials of about 5 minutes per pair.
#   dronesearch sweep configs/sweeps/issue9_entropy_early.yaml --workers 2
name: issue9_entropy_early
description: "entropy weight reaching 0 at 60% of the budget, fast.yaml and its wall-inset variant"
grid:
  base: [../ablations/fast_centre_probe.yaml, ../ablations/fast_wall_inset.yaml]
  learner.ent_coef_end_fraction: [0.6]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
