# Written when fast.yaml was ablations/fast_no_warmup.yaml (until 2026-12-18): "fast.yaml" below
# means that config; today's ramps the learning rate in.
# A labelled variant of fast.yaml (ablations/fast_no_warmup.yaml): the same DA2C learners and
# observations, trained in a world whose walls are fenced and evaluated in the paper's world. In
# training, a move toward a wall nearer than 1.6 m (from there no move crosses a wall under the
# paper's noise) is refused and costs the 500 of a crash, but the drone flies on; every evaluation
# plays the paper's world, where that move is a crash. A training-time change of the world, so it
# is reported as a variant, never as the paper's method.
# Why (issue 9, goal 2): with fast.yaml, some seeds train one drone into a fixed path that
# ends in a wall. A drone that crashes learns nothing after the crash, and a move that
# avoids the wall once only delays the crash by a step while its policy next to the wall
# still flies into it; a drone that lives on after its wall contact can learn what to do
# instead. Measured: configs/sweeps/issue9_train_fence.yaml, docs/REPRODUCTION.md.
base: ../ablations/fast_no_warmup.yaml
name: fast_train_fence
train:
  world:
    geofence_m: 1.6
    reward:
      geofence_penalty: 500.0
