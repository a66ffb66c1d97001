# Written when fast.yaml was ablations/fast_centre_probe.yaml (until 2026-12-16): "today's" below
# means that config.
# Issue 9: most targets today's greedy teams miss lie within 2 m of a wall, in an edge cell
# whose centre (2.5 m from the wall with 5 m cells) a camera has swept although the strip
# along the wall was not seen (docs/REPRODUCTION.md, "Where the greedy team misses
# targets"). Hypothesis: smaller coverage cells put the edge cells' centres nearer the
# walls (3.75 m cells: 16 x 12, centres 1.9 m in), so the `frontier` features keep a drone
# at a wall strip until its camera has come closer to it, and fewer targets are missed.
# fast.yaml with 3.75 m cells, seeds 0 and 1 first (today's: 2637.3, 2641.2).
# Expected runtime on 2 cores (--workers 2): 2 trials of about 5 minutes.
#   dronesearch sweep configs/sweeps/issue9_cell_size.yaml --workers 2
name: issue9_cell_size
description: "fast.yaml with 3.75 m coverage cells (edge-cell centres nearer the walls)"
base: ../ablations/fast_centre_probe.yaml
grid:
  world.observation.coverage_cell_m: [3.75]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
