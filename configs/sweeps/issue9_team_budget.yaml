# Issue 9, goal 2 greedy: does a budget that grows with the team size close the 4- and 5-drone
# gap? fast.yaml before this sweep (6 M world-steps) was within 2% of the scripted sweep greedy
# at every grid point except 4 drones (96.6%) and 5 drones (97.3%), where a drone parks (turns
# its camera in place) in states late in an episode that few training episodes reach; sampled,
# the same teams are within 0.5% (docs/REPRODUCTION.md "Why greedy teams miss a target: parked
# drones").
# The hypothesis: those states need more training, as twice the budget closed the inset
# variant's greedy gap at 3 x 3 ("The budget is what the greedy teams lack"). The budget here is
# 2 M world-steps per drone (8 M for 4 drones, 10 M for 5, 12 M for 6; 6 M for 3 is fast.yaml's).
# The 6 M controls are issue9_lr_warmup_goal2.yaml's trials of the same seeds (the same runs as
# fast.yaml's were then). The grid is a diagonal, so run it with --only:
#   dronesearch sweep configs/sweeps/issue9_team_budget.yaml --workers 2 \
#     --only 'n_drones=4__total_steps=8000000__*' --only 'n_drones=5__total_steps=10000000__*' \
#     --only 'n_drones=6__total_steps=12000000__seed=[012]'
# Result (docs/REPRODUCTION.md "A budget that grows with the team"; summaries
# docs/goal2/team_budget/team_budget.csv and team_budget_sampled.csv), greedy, learned / sweep:
# 4 drones 98.9% (96.6% at 6 M), 5 drones 98.6% (97.3%), 6 drones 99.4% (98.1%); sampled
# 99.5%, 99.7%, 99.5%. Greedy misses of 200 fresh episodes per trial (loops.py): 18, 10, 1
# (44, 14, 10 at 6 M). Training 555-605 s, 826-1017 s, 1783-1826 s, side by side. Seeds 3-4
# at 4 and 5 drones: over five seeds 99.2% and 98.7% greedy (6 drones: seeds 0-2). This budget
# became fast.yaml's train.total_steps_by_team_size, so fig7_team_size.yaml trains these runs.
# Expected runtime on 2 cores (--workers 2): about 10, 15 and 30 minutes per trial.
name: issue9_team_budget
description: "goal 2 greedy: fast.yaml with 2 M world-steps per drone at 4-6 drones"
base: ../fast.yaml
overrides:
  # fast.yaml now has these budgets itself; cleared here so that the grid's budget is the one
  # each trial trains for (the runs are the same).
  train.total_steps_by_team_size: {}
grid:
  world.n_drones: [4, 5, 6]
  train.total_steps: [8000000, 10000000, 12000000]
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 500
  policies: [learned, sweep]
