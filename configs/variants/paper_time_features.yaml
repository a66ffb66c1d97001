# The tuned learner of fast.yaml (configs/studies/fast_a2c.yaml's best trial) with the paper's
# observation plus the battery left (`features: [paper, time]`), a constant entropy weight and
# no learning-rate ramp. The config of the uncertain-worlds results
# (docs/results/uncertain-worlds.md); 6 M world-steps.
name: paper_time_features
seed: 0
world:
  area_width_m: 60.0
  area_height_m: 45.0
  max_steps: 900
  n_drones: 3
  n_targets: 3
  start: corner
  observation:
    features: [paper, time]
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
  ent_coef_final: null      # a constant entropy weight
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
