# A learner option the paper leaves open, on paper.yaml (Table I): SB3's orthogonal initialisation
# on or off. Five seeds, 500 paired evaluation episodes. Results: docs/results/table1-settings.md.
# Expected runtime on 2 cores: 10-15 trials of 2 to 9 minutes (a team that crashes early ends its
# 500 episodes sooner) plus a minute of evaluation each.
#   dronesearch sweep configs/sweeps/paper/learner_ortho_init.yaml --workers 2
name: learner_ortho_init
description: "Table I (paper.yaml) with SB3's orthogonal initialisation on (SB3) and off"
base: ../../paper.yaml
grid:
  learner.policy_kwargs.ortho_init: [true, false]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, wall_avoiding_safe, lawnmower]
