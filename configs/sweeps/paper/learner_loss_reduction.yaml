# A learner option the paper leaves open, on paper.yaml (Table I): the A2C loss reduction: mean
# (SB3) or sum (the paper's Algorithm 2). Five seeds, 500 paired evaluation episodes. Results:
# docs/results/table1-settings.md. Expected runtime on 2 cores: 10-15 trials of 2 to 9 minutes (a
# team that crashes early ends its 500 episodes sooner) plus a minute of evaluation each.
#   dronesearch sweep configs/sweeps/paper/learner_loss_reduction.yaml --workers 2
name: learner_loss_reduction
description: "Table I (paper.yaml) with the A2C loss reduction varied: mean (SB3), sum (Algorithm 2)"
base: ../../paper.yaml
grid:
  learner.loss_reduction: [mean, sum]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, wall_avoiding_safe, lawnmower]
