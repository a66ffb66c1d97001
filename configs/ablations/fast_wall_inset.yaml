# Written when fast.yaml was ablations/fast_no_warmup.yaml (until 2026-12-18): "today's fast.yaml"
# below means that config; today's ramps the learning rate in.
# ablations/fast_centre_probe.yaml (fast.yaml until 2026-12-16) with the edge cells of the
# coverage memory probed 1 m inside the wall and the `frontier` features pointing at that
# probe (issue 9, docs/REPRODUCTION.md "Where the greedy team misses targets"): better with
# sampled actions than that config (2645.7 against 2639.3 over five seeds), worse greedy
# (2588.0 against 2637.6). With the `stagnation` feature added (and `stagnation_steps: 200`)
# it is today's fast.yaml.
base: fast_centre_probe.yaml
name: fast_wall_inset
world:
  observation:
    coverage_probe: wall
    coverage_wall_inset_m: 1.0
    frontier_target: probe
