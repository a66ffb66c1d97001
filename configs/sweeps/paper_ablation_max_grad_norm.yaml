# Part of the paper ablation (docs/REPRODUCTION.md, "Learner options the paper leaves
# open"): configs/paper.yaml (Table I: one world, raw rewards, 500 training episodes) with
# one learner option the paper does not state varied at a time, to find why Table I does
# not learn here. One file per candidate, since a grid is a cartesian product; each has
# its own paper.yaml reference arm (the first value), so each file is a paired comparison.
# Candidate: gradient clipping. SB3's A2C clips the global gradient norm at 0.5; the paper
# names no clipping (null: none). 2 values x 5 seeds = 10 trials.
# Expected runtime on 2 cores (--workers 2): a Table I trial trained 89 s when its team
# did not learn (500 episodes ending early in crashes, 72 k world-steps); 500 episodes that
# run to the time limit are 450 k world-steps, roughly 9 minutes; plus about a minute of
# evaluation (500 episodes x 5 policies).
#   dronesearch sweep configs/sweeps/paper_ablation_max_grad_norm.yaml --workers 2
name: paper_ablation_max_grad_norm
description: "Table I (paper.yaml) with gradient clipping varied: 0.5 (SB3), none"
base: ../paper.yaml
grid:
  learner.max_grad_norm: [0.5, null]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, wall_avoiding_safe, sweep]
