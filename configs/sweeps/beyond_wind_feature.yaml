# Issue 13, beyond the paper: as beyond_wind.yaml (fast.yaml trained in a steady 0.3 m/s wind
# blowing west), with the drones observing the wind (the `wind` feature: wind_east,
# wind_north / commanded speed). Does seeing the wind help the learned team hold its ground?
# One seed (session-sized); evaluated greedily on 500 paired episodes (eval seed 12345).
# Expected runtime on 2 cores: about 6 minutes.
#   dronesearch sweep configs/sweeps/beyond_wind_feature.yaml --workers 1
name: beyond_wind_feature
description: "fast_time_only.yaml trained with a steady 0.3 m/s wind blowing west, observing the wind"
base: ../ablations/fast_time_only.yaml
overrides:
  world.wind: {velocity_mps: [-0.3, 0.0], gust_std_mps: 0.0}
  world.observation.features: [paper, time, wind]
seeds: [0]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, sweep]
