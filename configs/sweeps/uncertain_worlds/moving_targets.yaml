# A world where a fixed plan breaks (targets move at 0.2 m/s, bounce):
# variants/paper_time_features.yaml trained in it, evaluated on 500 paired episodes beside the
# baselines. Results: docs/results/uncertain-worlds.md. Expected runtime on 2 cores: 3 trials of
# about 6 minutes.
#   dronesearch sweep configs/sweeps/uncertain_worlds/moving_targets.yaml --workers 1
name: moving_targets
description: "paper_time_features.yaml trained with every target moving at 0.2 m/s (constant velocity, reflected at the walls)"
base: ../../variants/paper_time_features.yaml
overrides:
  world.targets_motion: {model: bounce, speed_mps: 0.2}
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, lawnmower]
