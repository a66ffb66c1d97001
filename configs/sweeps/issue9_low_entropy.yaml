# The centre-probe arm was `base=fast__*` in docs/issue9_tail/issue9_low_entropy.csv, when it was
# fast.yaml; it is the same config under its new name, `base=fast_centre_probe__*`.
# Issue 9: the greedy teams loop where the sampled ones do not, and the policies end training
# with 0.5-0.9 nats of entropy whatever the schedule's end (issue9_entropy_early.yaml).
# Hypothesis: that entropy is what the bonus asked for all along (0.0128 at the start, from a
# study on the config before the frontier features); a smaller bonus (0.005, still decaying
# to 0) leaves sharper policies whose greedy play is closer to their sampled play, now that
# the frontier features do part of the exploring. On fast.yaml and its wall-inset variant.
# Result (docs/REPRODUCTION.md): rejected; fast.yaml 2078.6 / 2443.2 (seeds 0 / 1), the inset
# variant 2600.3 / 2647.1.
# Expected runtime on 2 cores (--workers 2): 2 trials of about 5 minutes per pair.
#   dronesearch sweep configs/sweeps/issue9_low_entropy.yaml --workers 2
name: issue9_low_entropy
description: "entropy weight 0.005 decaying to 0, fast.yaml and its wall-inset variant"
grid:
  base: [../ablations/fast_centre_probe.yaml, ../ablations/fast_wall_inset.yaml]
  learner.ent_coef: [0.005]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
