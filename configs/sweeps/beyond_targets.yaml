# Issue 13, beyond the paper: the headline method as it was when these ran
# (ablations/fast_time_only.yaml: fast.yaml before the frontier features; 6 M world-steps) trained in a dynamic world: every target moves at 0.2 m/s (constant velocity, reflected at the walls).
# Three seeds, each evaluated greedily on 500 paired episodes (eval seed 12345) beside the
# baselines, in the world it was trained in. The robustness arm (the headline team trained in
# the static paper world, evaluated in this one) is in docs/BEYOND.md.
# Expected runtime on 2 cores, one trial at a time: 3 trials of about 6 minutes.
#   dronesearch sweep configs/sweeps/beyond_targets.yaml --workers 1
name: beyond_targets
description: "fast_time_only.yaml trained with every target moves at 0.2 m/s (constant velocity, reflected at the walls)"
base: ../ablations/fast_time_only.yaml
overrides:
  world.targets_motion: {model: bounce, speed_mps: 0.2}
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, sweep]
