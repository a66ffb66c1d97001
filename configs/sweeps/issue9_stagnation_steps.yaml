# Written when fast.yaml was ablations/fast_no_warmup.yaml (until 2026-12-18): "today's fast.yaml"
# below means that config; today's ramps the learning rate in.
# Issue 9: the wall-inset memory with the `stagnation` feature saturating at 100 steps
# (configs/sweeps/issue9_stagnation.yaml) scores 2649.4 +- 4.1 greedy over seeds 0-4, 0.6
# short of the goal's 2650. What it still loses against the sweep (2665.9 in 113.8 steps) is
# mostly time: its greedy teams find every target in 125-149 steps (seed 5: 177).
# Hypothesis: a drone that has stopped gaining cells should see that sooner.
# `stagnation_steps` is the count at which the feature saturates (that sweep: 100); 50 makes
# it twice as steep and saturate after 50 idle steps, 200 the other way. Seed 0 first: 50
# scored 2616.5, 200 2656.2 (100: 2651.9), so 200 went on to seeds 1-4 (`--only
# 'stagnation_steps=200__*'`) and 50 stopped there. Result (docs/REPRODUCTION.md "How soon a
# drone sees it is stuck"): 200 scores 2656.2, 2649.6, 2661.2, 2641.6, 2659.1 = 2653.6 +-
# 8.0, better than 100 on 4 seeds of 5, 98.4-100% finding every target, no crash: today's
# configs/fast.yaml (the grid value overrides fast.yaml's own 200).
# Expected runtime on 2 cores (--workers 2): 6 trials (the two commands; the whole grid is 10)
# of about 4-5 minutes, two side by side,
# on the machine of docs/REPRODUCTION.md's tables (24 k world-steps/s for fast.yaml).
#   dronesearch sweep configs/sweeps/issue9_stagnation_steps.yaml --workers 2 --only '*seed=0'
#   dronesearch sweep configs/sweeps/issue9_stagnation_steps.yaml --workers 2 --only 'stagnation_steps=200__*'
name: issue9_stagnation_steps
description: "fast.yaml with the stagnation feature saturating after 50 or 200 idle steps"
base: ../ablations/fast_no_warmup.yaml
grid:
  world.observation.stagnation_steps: [50, 200]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
