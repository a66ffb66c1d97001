# ablations/fast_centre_probe.yaml (fast.yaml until 2026-12-16) plus the `stagnation`
# feature: the steps since the drone's own memory last gained a cell, / 100, capped at 1
# (issue 9, docs/REPRODUCTION.md "A way out of the loop"). A greedy drone whose observation
# repeats goes round the same loop for ever; this value grows while it does, so what it sees
# changes and the policy can learn to leave. Own memory only: still DA2C. Everything else,
# the 6 M world-step budget included, is that config's.
#   dronesearch sweep configs/sweeps/issue9_stagnation_centre.yaml --workers 2   (five seeds)
base: fast_centre_probe.yaml
name: fast_stagnation
world:
  observation:
    features: [paper, time, frontier, stagnation]
    stagnation_steps: 100
