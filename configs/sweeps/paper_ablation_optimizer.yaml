# Part of the paper ablation (docs/REPRODUCTION.md, "Learner options the paper leaves
# open"): configs/paper.yaml (Table I: one world, raw rewards, 500 training episodes) with
# one learner option the paper does not state varied at a time, to find why Table I does
# not learn here. One file per candidate, since a grid is a cartesian product; each has
# its own paper.yaml reference arm (the first value), so each file is a paired comparison.
# Candidate: the optimizer. SB3's A2C default is RMSprop (alpha 0.99, eps 1e-5, as A3C);
# Adam (eps 1e-5, SB3's) and plain SGD (no momentum, no per-parameter step sizes) at the
# paper's learning rate 1e-4. 3 values x 5 seeds = 15 trials.
# Expected runtime on 2 cores (--workers 2): a Table I trial trained 89 s when its team
# did not learn (500 episodes ending early in crashes, 72 k world-steps); 500 episodes that
# run to the time limit are 450 k world-steps, roughly 9 minutes; plus about a minute of
# evaluation (500 episodes x 5 policies).
#   dronesearch sweep configs/sweeps/paper_ablation_optimizer.yaml --workers 2
name: paper_ablation_optimizer
description: "Table I (paper.yaml) with the A2C optimizer varied: rmsprop (SB3), adam, sgd"
base: ../paper.yaml
grid:
  learner.optimizer: [rmsprop, adam, sgd]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, wall_avoiding_safe, sweep]
