# Written when fast.yaml was ablations/fast_no_warmup.yaml (until 2026-12-18): "fast.yaml" below
# means that config; today's ramps the learning rate in.
# Issue 9, goal 2 with the labelled variant configs/variants/fast_train_fence50.yaml (a fence
# with a penalty of 50 in training only, evaluated in the paper's world): every team size 2-6
# with 3 targets and every target count 2-6 with 3 drones, three seeds, as
# configs/sweeps/fig7_team_size.yaml and fig8_targets.yaml do for fast.yaml. The 3 x 3 point
# and the 2- and 5-drone trials run by issue9_train_fence_penalty.yaml (the same config and
# seeds) are not rerun; the grid is a cross, so run it with --only.
# Result (docs/REPRODUCTION.md "The fence-in-training variant on the whole goal-2 grid";
# summary docs/goal2/crash_lock/fence50_goal2.csv): no crash lock in any trial, but goal 2 is
# not met: learned / sweep 99.7%, 99.0%, 98.8%, 97.5%, 97.5% for 2-6 drones and 95.2%,
# 99.0%, 99.0%, 99.4%, 99.4% for 2-6 targets. The weakest seeds miss targets when greedy
# (2 targets seed 2: 1582.3 greedy, 1755.0 sampled).
# Expected runtime on 2 cores (--workers 2): 5-6 minutes per trial of 2 or 3 drones, 9-10 for
# 4-6 drones, two side by side: about 80 minutes for the 21 new trials.
#   dronesearch sweep configs/sweeps/issue9_fence50_goal2.yaml --workers 2 \
#     --only 'n_drones=2__n_targets=3__seed=[02]' --only 'n_drones=[46]__n_targets=3__*' \
#     --only 'n_drones=5__n_targets=3__seed=[01]' --only 'n_drones=3__n_targets=[2456]__*'
name: issue9_fence50_goal2
description: "goal 2's grid with the fence-in-training variant, fence penalty 50"
base: ../variants/fast_train_fence50.yaml
grid:
  world.n_drones: [2, 3, 4, 5, 6]
  world.n_targets: [2, 3, 4, 5, 6]
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, sweep]
