# Issue 9: the inset variant's greedy teams catch up at 12 M world-steps
# (issue9_wall_inset_budget.yaml), where the entropy weight also decays half as fast: the
# policies explore for longer. Hypothesis: at 6 M a higher starting entropy weight (0.02
# against 0.0128, still decaying linearly to 0 over the budget) explores more of the late,
# rarely reached states where greedy teams loop, and still ends sharp. (The opposite, 0.005,
# was rejected: issue9_low_entropy.yaml.) Run on the inset's two worst greedy seeds at 6 M
# (1 and 2: 2566.3 / 2569.6).
# Not run: both trials were stopped a few minutes in to free the cores for
# issue9_stagnation.yaml, whose feature closed most of the gap this sweep aims at.
# Expected runtime on 2 cores (--workers 2): 2 trials of about 4-5 minutes side by side on
# the machine of docs/REPRODUCTION.md's tables (24 k world-steps/s for fast.yaml).
#   dronesearch sweep configs/sweeps/issue9_wall_inset_entropy.yaml --workers 2
name: issue9_wall_inset_entropy
description: "the wall-inset variant of fast.yaml with entropy weight 0.02 decaying to 0"
base: ../ablations/fast_wall_inset.yaml
grid:
  learner.ent_coef: [0.02]
seeds: [1, 2]
eval:
  episodes: 500
  policies: [learned, sweep]
