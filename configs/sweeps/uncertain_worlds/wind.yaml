# A world where a fixed plan breaks (a steady 0.3 m/s wind): variants/paper_time_features.yaml
# trained in it, evaluated on 500 paired episodes beside the baselines. Results:
# docs/results/uncertain-worlds.md. Expected runtime on 2 cores: 3 trials of about 6 minutes.
#   dronesearch sweep configs/sweeps/uncertain_worlds/wind.yaml --workers 1
name: wind
description: "paper_time_features.yaml trained with a steady 0.3 m/s wind blowing west (towards the start corner's wall)"
base: ../../variants/paper_time_features.yaml
overrides:
  world.wind: {velocity_mps: [-0.3, 0.0], gust_std_mps: 0.0}
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, lawnmower]
