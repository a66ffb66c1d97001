# A world where a fixed plan breaks (a steady 0.3 m/s wind, observed):
# variants/paper_time_features.yaml trained in it, evaluated on 500 paired episodes beside the
# baselines. Results: docs/results/uncertain-worlds.md. Expected runtime on 2 cores: 1 trial of
# about 6 minutes.
#   dronesearch sweep configs/sweeps/uncertain_worlds/wind_feature.yaml --workers 1
name: wind_feature
description: "paper_time_features.yaml trained with a steady 0.3 m/s wind blowing west, observing the wind"
base: ../../variants/paper_time_features.yaml
overrides:
  world.wind: {velocity_mps: [-0.3, 0.0], gust_std_mps: 0.0}
  world.observation.features: [paper, time, wind]
seeds: [0]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, lawnmower]
