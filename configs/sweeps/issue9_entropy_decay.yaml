# Written when fast.yaml was ablations/fast_centre_probe.yaml (until 2026-12-16): "today's" below
# means that config.
# Issue 9: fast.yaml's greedy team falls behind its own sampled team on some seeds (seed 3:
# greedy 2363.8, sampled 2619.2 after 6 M world-steps, docs/REPRODUCTION.md). Hypothesis: the
# policy is still stochastic where the greedy team goes, and its most probable action there
# repeats a loop. Decaying the entropy weight linearly to 0 over the budget sharpens the
# policy by the end of training. fast.yaml with `learner.ent_coef_final: 0` (today's fast.yaml
# has it, so these trials are fast.yaml's own), first on the seed that fails greedily (3) and
# on one that does not (2), then on the other three; compare with the same seeds of
# configs/sweeps/fast_5min.yaml (ablations/fast_constant_entropy.yaml).
# Expected runtime on 2 cores (--workers 2): 5 trials of about 5 minutes, 15-18 minutes.
#   dronesearch sweep configs/sweeps/issue9_entropy_decay.yaml --workers 2
name: issue9_entropy_decay
description: "fast.yaml with the entropy weight decaying linearly to 0, 5 seeds"
base: ../ablations/fast_centre_probe.yaml
grid:
  learner.ent_coef_final: [0.0]
seeds: [3, 2, 0, 1, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
