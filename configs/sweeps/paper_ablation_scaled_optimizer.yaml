# Part of the paper ablation (docs/REPRODUCTION.md, "Learner options the paper leaves
# open"), second round: the one candidate that made Table I learn on its own
# (`reward_scale: 0.01`, paper_ablation_reward_scale.yaml) combined with the optimizer,
# which on raw rewards changed nothing. configs/paper.yaml with training rewards x 0.01 and
# RMSprop (SB3's; the same runs as reward_scale=0.01 in paper_ablation_reward_scale.yaml)
# or Adam. 2 values x 5 seeds = 10 trials; the RMSprop arm repeats the reward-scale file's,
# so `--only 'optimizer=adam__*'` runs the new arm alone.
# Result (docs/REPRODUCTION.md, "Learner options the paper leaves open"): Adam with scaled
# rewards learns about as far as RMSprop (final training return 1579.0 +- 134.1 against
# 1626.1 +- 98.7; greedy 461.3 +- 275.6; sampled 1523.5 +- 254.3).
# Expected runtime on 2 cores (--workers 2): a Table I trial that learns runs about 300 k
# world-steps in its 500 episodes, 5-6 minutes on a free core, plus a minute of evaluation.
#   dronesearch sweep configs/sweeps/paper_ablation_scaled_optimizer.yaml --workers 2
name: paper_ablation_scaled_optimizer
description: "Table I (paper.yaml) with training rewards x 0.01, and RMSprop (SB3) or Adam"
base: ../paper.yaml
overrides:
  learner.reward_scale: 0.01
grid:
  learner.optimizer: [rmsprop, adam]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, wall_avoiding_safe, sweep]
