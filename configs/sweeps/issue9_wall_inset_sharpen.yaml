# Issue 9: the two changes together: edge cells probed 1 m inside the wall with the frontier
# pointing at the probe (configs/sweeps/issue9_wall_inset.yaml) and the entropy weight decaying
# to a penalty (configs/sweeps/issue9_sharpen.yaml).
# Result (docs/REPRODUCTION.md): rejected; seeds 0 / 1 2626.2 / 2604.5 against the inset's
# 2652.8 / 2566.3.
# Expected runtime on 2 cores (--workers 2): 2 trials of about 5 minutes per pair of seeds.
#   dronesearch sweep configs/sweeps/issue9_wall_inset_sharpen.yaml --workers 2
name: issue9_wall_inset_sharpen
description: "fast.yaml, edge cells probed 1 m inside the wall, entropy decaying to -0.004"
base: ../ablations/fast_centre_probe.yaml
overrides:
  world.observation.coverage_probe: wall
  world.observation.frontier_target: probe
  world.observation.coverage_wall_inset_m: 1.0
grid:
  learner.ent_coef_final: [-0.004]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
