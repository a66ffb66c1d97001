# A learner option the paper leaves open, on paper.yaml (Table I): gradient clipping: 0.5 (SB3) or
# none. Five seeds, 500 paired evaluation episodes. Results: docs/results/table1-settings.md.
# Expected runtime on 2 cores: 10-15 trials of 2 to 9 minutes (a team that crashes early ends its
# 500 episodes sooner) plus a minute of evaluation each.
#   dronesearch sweep configs/sweeps/paper/learner_max_grad_norm.yaml --workers 2
name: learner_max_grad_norm
description: "Table I (paper.yaml) with gradient clipping varied: 0.5 (SB3), none"
base: ../../paper.yaml
grid:
  learner.max_grad_norm: [0.5, null]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, wall_avoiding_safe, lawnmower]
