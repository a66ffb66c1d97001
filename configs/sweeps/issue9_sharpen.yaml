# Issue 9: the greedy team loses to its own sampled self. At the end of fast.yaml's training
# each policy's entropy is still 0.7-1.0 nats (of ln 6 = 1.79; TensorBoard
# drone_*/train/entropy_loss), so training plays a far more random team than greedy evaluation
# does, and the greedy team's fixed points (a drone circling or spinning in place for hundreds
# of steps while a target is left) are never met, let alone trained away, in training.
# Hypothesis: an entropy weight decaying past zero (0.0128 -> -0.004: a penalty over the last
# quarter of the run) sharpens each policy toward its greedy action, so training meets and
# removes those loops.
# Result (docs/REPRODUCTION.md): rejected; seeds 0 / 1 2570.2 (0.044 crashes / ep.) / 2630.4,
# the entropy at the end hardly moves (0.57 nats on seed 0). Seeds 2-4 not run.
# Expected runtime on 2 cores (--workers 2): 2 trials of about 5 minutes per pair of seeds.
#   dronesearch sweep configs/sweeps/issue9_sharpen.yaml --workers 2
name: issue9_sharpen
description: "fast.yaml with the entropy weight decaying to a penalty (-0.004)"
base: ../ablations/fast_centre_probe.yaml
grid:
  learner.ent_coef_final: [-0.004]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
