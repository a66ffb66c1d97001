# A learner option the paper leaves open, on paper.yaml (Table I): the optimizer (RMSprop or Adam)
# with training rewards x 0.01. Five seeds, 500 paired evaluation episodes. Results:
# docs/results/table1-settings.md. Expected runtime on 2 cores: 10 trials of 5-6 minutes plus a
# minute of evaluation each.
#   dronesearch sweep configs/sweeps/paper/learner_scaled_optimizer.yaml --workers 2
name: learner_scaled_optimizer
description: "Table I (paper.yaml) with training rewards x 0.01, and RMSprop (SB3) or Adam"
base: ../../paper.yaml
overrides:
  learner.reward_scale: 0.01
grid:
  learner.optimizer: [rmsprop, adam]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, wall_avoiding_safe, lawnmower]
