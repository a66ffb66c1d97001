# Fig. 7 of the paper: team sizes 2 to 6 drones, 3 targets, fast.yaml (its budget grows with the
# team: train.total_steps_by_team_size), three seeds, 500 paired evaluation episodes. Results:
# docs/results/fig7-team-size.md. `--only '*seed=0'` runs one seed of each. Expected runtime on 2
# cores: 15 trials of 5 to 30 minutes, about 2 hours.
#   dronesearch sweep configs/sweeps/paper/fig7_team_size.yaml --workers 2
name: fig7_team_size
description: "Fig. 7: team size 2..6 drones, 3 targets, 500 evaluation episodes"
base: ../../fast.yaml
grid:
  world.n_drones: [2, 3, 4, 5, 6]
overrides:
  world.n_targets: 3
seeds: [0, 1, 2]
eval:
  episodes: 500
  policies: [learned, random, wall_avoiding, lawnmower]
