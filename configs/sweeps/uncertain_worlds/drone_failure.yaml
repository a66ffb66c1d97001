# A world where a fixed plan breaks (drone 0 fails at step 50): variants/paper_time_features.yaml
# trained in it, evaluated on 500 paired episodes beside the baselines. Results:
# docs/results/uncertain-worlds.md. Expected runtime on 2 cores: 3 trials of about 6 minutes.
#   dronesearch sweep configs/sweeps/uncertain_worlds/drone_failure.yaml --workers 1
name: drone_failure
description: "paper_time_features.yaml trained with a teammate (drone 0) failing at step 50, no crash penalty"
base: ../../variants/paper_time_features.yaml
overrides:
  world.failures.scheduled: [{drone: 0, step: 50}]
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, lawnmower]
