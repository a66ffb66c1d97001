# Part of the paper ablation (docs/REPRODUCTION.md, "Learner options the paper leaves
# open"): configs/paper.yaml (Table I: one world, raw rewards, 500 training episodes) with
# one learner option the paper does not state varied at a time, to find why Table I does
# not learn here. One file per candidate, since a grid is a cartesian product; each has
# its own paper.yaml reference arm (the first value), so each file is a paired comparison.
# Candidate: the training reward's scale. The paper trains on raw rewards (+900 a target,
# -500 a crash); fast.yaml scales them by 0.01 for training (reported returns stay in the
# paper's units). 2 values x 5 seeds = 10 trials.
# Expected runtime on 2 cores (--workers 2): a Table I trial trained 89 s when its team
# did not learn (500 episodes ending early in crashes, 72 k world-steps); 500 episodes that
# run to the time limit are 450 k world-steps, roughly 9 minutes; plus about a minute of
# evaluation (500 episodes x 5 policies).
#   dronesearch sweep configs/sweeps/paper_ablation_reward_scale.yaml --workers 2
name: paper_ablation_reward_scale
description: "Table I (paper.yaml) with the training reward scale varied: 1 (raw, the paper), 0.01"
base: ../paper.yaml
grid:
  learner.reward_scale: [1.0, 0.01]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, wall_avoiding_safe, sweep]
