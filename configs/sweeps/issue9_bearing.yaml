# The centre-probe arm was `base=fast__*` in docs/issue9_tail/issue9_bearing.csv, when it was
# fast.yaml; it is the same config under its new name, `base=fast_centre_probe__*`.
# Issue 9: why greedy teams miss targets that sampled ones find. In seed 2 of the inset-wall-
# probe variant (configs/ablations/fast_wall_inset.yaml), drone 1 ends every greedy episode
# that misses a target (7 of the first 100) in the same circuit of moves and camera turns, its
# own frontier 1-6 m away, and 5 of the 7 missed targets lie inside that circuit, which its
# camera never turns to (`python docs/issue9_tail/loops.py RUN_DIR --show 7`).
# Turning toward the frontier needs the cross product of two world-frame directions (the
# frontier's and the yaw's), which a ReLU network has to learn, and a greedy policy that has
# not learned it well never turns; a sampled one turns by chance.
# Hypothesis: handing over the frontier's bearing in the camera's frame (`frontier_bearing`:
# cos and sin of the angle from the yaw to the nearest unswept cell) removes those loops.
# On fast.yaml and on its wall-inset variant, seeds 0 and 1 first.
# Result (docs/REPRODUCTION.md, "Making greedy play the policy that was trained"): rejected;
# fast.yaml 2598.2 / 2622.7 (seeds 0 / 1), the inset variant 2648.9, 2606.3, 2577.8, 2140.9,
# 2633.8 (seeds 0-4). Seeds 0-3 trained at commit a203c4e, before the bearing was clipped to
# [-1, 1] against float32 rounding (at most 4e-7); seed 4 was resumed after the clip.
# Expected runtime on 2 cores (--workers 2): 2 trials of about 5 minutes per pair.
#   dronesearch sweep configs/sweeps/issue9_bearing.yaml --workers 2
name: issue9_bearing
description: "the frontier's bearing in the camera frame, fast.yaml and its wall-inset variant"
grid:
  base: [../ablations/fast_centre_probe.yaml, ../ablations/fast_wall_inset.yaml]
overrides:
  world.observation.features: [paper, time, frontier, frontier_bearing]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
