# The wall-inset variant of fast.yaml (configs/ablations/fast_wall_inset.yaml: edge cells of
# the coverage memory probed 1 m inside the wall, the `frontier` features pointing at that
# probe) plus the `stagnation` feature: the steps since the drone's own memory last gained a
# cell, / 100, capped at 1 (issue 9, docs/REPRODUCTION.md "A way out of the loop"). A greedy
# drone whose observation repeats goes round the same loop for ever; this value grows while
# it does, so what it sees changes. Own memory only: still DA2C. The same budget as
# fast.yaml (6 M world-steps).
#   dronesearch sweep configs/sweeps/issue9_stagnation.yaml --workers 2   (its five seeds)
name: fast_wall_inset_stagnation
seed: 0
world:
  area_width_m: 60.0
  area_height_m: 45.0
  max_steps: 900
  n_drones: 3
  n_targets: 3
  start: corner
  observation:
    features: [paper, time, frontier, stagnation]
    coverage_probe: wall
    coverage_wall_inset_m: 1.0
    frontier_target: probe
learner:
  algo: A2C
  sharing: independent
  learning_rate: 2.88e-3
  learning_rate_schedule: linear
  learning_rate_final_fraction: 0.0
  n_steps: 32
  gamma: 0.99
  gae_lambda: 0.98
  ent_coef: 0.0128
  ent_coef_final: 0.0
  vf_coef: 1.0
  max_grad_norm: 0.5
  normalize_advantage: true
  optimizer: null           # null: RMSprop (use_rms_prop's default); adam | sgd
  reward_scale: 0.01
  normalize_reward: false
  policy_kwargs:
    net_arch: {pi: [200, 100], vf: [200, 100]}
    activation_fn: relu
train:
  n_worlds: 64
  total_episodes: null
  # A step budget, not a wall-clock one, so that a config and seed give the same run on any
  # machine (the learning rate schedule also runs over it).
  total_steps: 6000000
  torch_threads: 1
  final_eval_episodes: 300
