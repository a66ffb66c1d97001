# Written when fast.yaml was ablations/fast_no_warmup.yaml (until 2026-12-18): "fast.yaml" below
# means that config; today's ramps the learning rate in.
# A labelled variant of configs/fast.yaml: configs/variants/fast_train_fence.yaml (trained in
# a fenced world, evaluated in the paper's world) with a fence penalty of 50 instead of a
# crash's 500. A training-time change of the world and its reward, so it is reported as a
# variant, never as the paper's method.
# Why (issue 9, goal 2): with 500 a drone can pay the fence many times per episode early in
# training, where it pays a crash once, and the 3 x 3 point falls to 2629.7 over five seeds;
# with 50 it scores 2647.0 and the crash-locked trials of fast.yaml stay unlocked
# (configs/sweeps/issue9_train_fence_penalty.yaml, docs/REPRODUCTION.md "The crash-locked
# drone"). The whole goal-2 grid: configs/sweeps/issue9_fence50_goal2.yaml.
base: fast_train_fence.yaml
name: fast_train_fence50
train:
  world:
    reward:
      geofence_penalty: 50.0
