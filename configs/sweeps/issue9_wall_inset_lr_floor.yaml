# Issue 9: with the inset wall probe (configs/sweeps/issue9_wall_inset.yaml) the sampled
# policies play better than fast.yaml's (2645.7 against 2639.3 on the paired episodes) but
# their greedy teams fall behind them (2535.8-2615.7 on four seeds of five): the
# policies end with 0.7-0.9 nats of entropy, so greedy play meets states training never did.
# The learning rate decays to 0 with the entropy weight, so nothing sharpens the policy once
# the bonus is gone (an entropy penalty did not either: configs/sweeps/issue9_sharpen.yaml).
# Hypothesis: a learning-rate floor (20% of the initial rate at the end) lets the last part
# of the run, with almost no entropy bonus, sharpen each policy so greedy play matches it.
# Result (docs/REPRODUCTION.md): rejected; seeds 0 / 1 2592.0 / 2605.2 (the inset alone:
# 2652.8 / 2566.3).
# Expected runtime on 2 cores (--workers 2): 2 trials of about 5 minutes per pair of seeds.
#   dronesearch sweep configs/sweeps/issue9_wall_inset_lr_floor.yaml --workers 2
name: issue9_wall_inset_lr_floor
description: "fast.yaml, edge cells probed 1 m inside the wall, learning rate decaying to 20%"
base: ../ablations/fast_centre_probe.yaml
overrides:
  world.observation.coverage_probe: wall
  world.observation.frontier_target: probe
  world.observation.coverage_wall_inset_m: 1.0
grid:
  learner.learning_rate_final_fraction: [0.2]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
