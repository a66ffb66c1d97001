# fast.yaml over a distribution of worlds: every world draws its options afresh at every reset
# (world.episode_draws, domain randomization), each option off in a quarter of the episodes.
# Failures at 1e-4..4e-4 per drone-step (the midpoint loses a drone in 1 - (1 - 2.5e-4)^2700
# = 49% of full 900-step episodes of 3 drones), wind up to 0.3 m/s from any direction with
# gusts up to half its speed, targets on a random walk or bouncing at 0.02..0.2 m/s, and a
# random prior of 1-3 Gaussian hot spots (sigma 3..8 m) holding 50..90% of the targets, which
# every drone observes (`prior`). The drawn values come with each episode's statistics.
# Baselines: `dronesearch eval --config robust --policies lawnmower prior_lawnmower random`.
base: fast.yaml
name: robust
world:
  observation:
    features: [paper, time, frontier, stagnation, prior]
  episode_draws:
    failures: {probability_per_step: [0.0001, 0.0004], off_share: 0.25}
    wind: {speed_mps: [0.0, 0.3], gust_ratio: [0.0, 0.5], off_share: 0.25}
    targets_motion: {models: [random_walk, bounce], speed_mps: [0.02, 0.2], off_share: 0.25}
    targets_prior:
      hot_spots: [1, 3]
      sigma_m: [3.0, 8.0]
      mass_in_spots: [0.5, 0.9]
      off_share: 0.25
