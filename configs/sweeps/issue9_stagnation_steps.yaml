# Issue 9: the candidate (today's configs/fast.yaml) scores 2649.4 +-
# 4.1 greedy over seeds 0-4, 0.6 short of the goal's 2650. What it still loses against the
# sweep (2665.9 in 113.8 steps) is mostly time: its greedy teams find every target in 125-149
# steps (seed 5: 177). Hypothesis: a drone that has stopped gaining cells should see that
# sooner. `stagnation_steps` is the count at which the feature saturates (the candidate: 100);
# 50 makes it twice as steep and saturate after 50 idle steps, 200 the other way. Screened on
# seeds 0-2 first, the better one then on seeds 3-4.
# Expected runtime on 2 cores (--workers 2): 6 trials of about 4-5 minutes, two side by side,
# on the machine of docs/REPRODUCTION.md's tables (24 k world-steps/s for fast.yaml).
#   dronesearch sweep configs/sweeps/issue9_stagnation_steps.yaml --workers 2 --only '*seed=[012]'
name: issue9_stagnation_steps
description: "the candidate with the stagnation feature saturating after 50 or 200 idle steps"
base: ../fast.yaml
grid:
  world.observation.stagnation_steps: [50, 200]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
