# A learner option the paper leaves open, on paper.yaml (Table I): the optimizer: RMSprop (SB3),
# Adam or SGD. Five seeds, 500 paired evaluation episodes. Results:
# docs/results/table1-settings.md. Expected runtime on 2 cores: 10-15 trials of 2 to 9 minutes (a
# team that crashes early ends its 500 episodes sooner) plus a minute of evaluation each.
#   dronesearch sweep configs/sweeps/paper/learner_optimizer.yaml --workers 2
name: learner_optimizer
description: "Table I (paper.yaml) with the A2C optimizer varied: rmsprop (SB3), adam, sgd"
base: ../../paper.yaml
grid:
  learner.optimizer: [rmsprop, adam, sgd]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, wall_avoiding_safe, lawnmower]
