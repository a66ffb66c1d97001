# Written when fast.yaml was ablations/fast_centre_probe.yaml (until 2026-12-16): "today's" below
# means that config.
# Issue 9: where do today's greedy teams miss targets? `python docs/issue9_misses/misses.py RUN`
# on seed 0 of configs/sweeps/issue9_entropy_decay.yaml: 10 of its 12 missed targets (500
# episodes) lie within 1.6 m of a wall, in an edge cell whose centre one drone's camera had
# swept, so its `frontier` features never sent it back. Hypothesis: probing the edge cells at
# their point on the wall (`world.observation.coverage_probe: wall`) keeps such cells on the
# frontier until a camera has reached the wall there, and the misses go away.
# fast.yaml with the wall probe, the same seeds as issue9_entropy_decay.yaml.
# Result (seeds 0 and 1, docs/REPRODUCTION.md "Where the greedy team misses targets"):
# rejected; seed 0 2535.2, seed 1 2149.3 (a drone learns to fly out at a corner), against
# 2637.3 and 2641.2 with the centre probes. Seeds 2-4 not run.
# Expected runtime on 2 cores (--workers 2): 5 trials of about 5 minutes, 13-15 minutes.
#   dronesearch sweep configs/sweeps/issue9_wall_probe.yaml --workers 2
name: issue9_wall_probe
description: "fast.yaml with edge cells probed at the wall (coverage_probe: wall), 5 seeds"
base: ../ablations/fast_centre_probe.yaml
grid:
  world.observation.coverage_probe: [wall]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
