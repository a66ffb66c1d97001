# The headline config: DA2C (an independent SB3 A2C per drone, 200-100 actor and critic) in the
# paper's world, 64 worlds in lockstep, training rewards x 0.01, the learner settings of
# configs/studies/fast_a2c.yaml with a learning-rate ramp and decaying entropy, and each
# drone's own coverage memory as features (`frontier`, `stagnation`; no communication).
# 6 M world-steps, 2 M per drone from 4 drones on. What each ingredient is worth:
# docs/results/what-makes-it-learn.md (configs/ablations/ remove one each).
name: fast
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
    stagnation_steps: 200
learner:
  algo: A2C
  sharing: independent
  learning_rate: 2.88e-3
  learning_rate_schedule: linear
  learning_rate_final_fraction: 0.0
  learning_rate_warmup_fraction: 0.15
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
  # A budget that grows with the team: a key of world.n_drones replaces total_steps.
  total_steps_by_team_size: {4: 8000000, 5: 10000000, 6: 12000000}
  torch_threads: 1
  final_eval_episodes: 300
