# Issue 13, beyond the paper: the headline method as it was when these ran
# (ablations/fast_time_only.yaml: fast.yaml before the frontier features; 6 M world-steps) trained in a dynamic world: a steady 0.3 m/s wind blowing west (towards the start corner's wall).
# Three seeds, each evaluated greedily on 500 paired episodes (eval seed 12345) beside the
# baselines, in the world it was trained in. The robustness arm (the headline team trained in
# the static paper world, evaluated in this one) is in docs/BEYOND.md.
# Expected runtime on 2 cores, one trial at a time: 3 trials of about 6 minutes.
#   dronesearch sweep configs/sweeps/beyond_wind.yaml --workers 1
name: beyond_wind
description: "fast_time_only.yaml trained with a steady 0.3 m/s wind blowing west (towards the start corner's wall)"
base: ../ablations/fast_time_only.yaml
overrides:
  world.wind: {velocity_mps: [-0.3, 0.0], gust_std_mps: 0.0}
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, sweep]
