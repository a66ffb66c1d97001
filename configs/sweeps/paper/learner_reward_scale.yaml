# A learner option the paper leaves open, on paper.yaml (Table I): the training reward scale: 1
# (raw, the paper) or 0.01. Five seeds, 500 paired evaluation episodes. Results:
# docs/results/table1-settings.md. Expected runtime on 2 cores: 10-15 trials of 2 to 9 minutes (a
# team that crashes early ends its 500 episodes sooner) plus a minute of evaluation each.
#   dronesearch sweep configs/sweeps/paper/learner_reward_scale.yaml --workers 2
name: learner_reward_scale
description: "Table I (paper.yaml) with the training reward scale varied: 1 (raw, the paper), 0.01"
base: ../../paper.yaml
grid:
  learner.reward_scale: [1.0, 0.01]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, wall_avoiding_safe, lawnmower]
