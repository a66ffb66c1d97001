# Written when fast.yaml was ablations/fast_centre_probe.yaml (until 2026-12-16): "today's" below
# means that config.
# Issue 9: today's greedy teams are faster than the scripted sweep in the median episode but
# lose to it on a tail of late finds (docs/REPRODUCTION.md, "Where the greedy team misses
# targets, or finds them late"). Hypothesis: with gamma 0.99 a target found 300 steps on is
# worth 5% of one found now, too little for the learners to see the cost of a strip left
# unswept; a longer horizon (0.995: 22%) makes the tail visible, a shorter one (0.98) hides
# it more. The direction test: fast.yaml with gamma 0.98 and 0.995 on seed 0 (today's
# 2637.3), then the better one on more seeds.
# Result (docs/REPRODUCTION.md): gamma 0.98 on seed 0 2618.6; gamma 0.995 on seeds 0-4
# 2639.3 +- 13.6 (today's 0.99: 2637.6 +- 2.8), fewer misses but longer searches; rejected.
# Expected runtime on 2 cores (--workers 2): 6 trials of about 5 minutes, about 15 minutes
# (gamma 0.98 ran on seed 0 only: --only 'gamma=0.98__seed=0' --only 'gamma=0.995*').
#   dronesearch sweep configs/sweeps/issue9_gamma_frontier.yaml --workers 2
name: issue9_gamma_frontier
description: "fast.yaml with a longer or shorter horizon (gamma 0.995, 0.98)"
base: ../ablations/fast_centre_probe.yaml
grid:
  learner.gamma: [0.995, 0.98]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
