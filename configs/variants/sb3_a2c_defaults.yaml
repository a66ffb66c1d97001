# fast.yaml's world and batching (64 worlds, rewards x 0.01) with SB3's A2C defaults for the
# learner (learning rate 7e-4 constant, entropy 0.01, n-step returns, raw advantages), the
# `paper` + `time` features and 12.5 M world-steps. The starting point of the hyperparameter
# study (configs/studies/fast_a2c.yaml) and of the observation comparison.
name: sb3_a2c_defaults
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
  learning_rate: 7.0e-4
  learning_rate_schedule: constant
  n_steps: 32
  gamma: 0.99
  gae_lambda: 1.0
  ent_coef: 0.01
  vf_coef: 1.0
  max_grad_norm: 0.5
  normalize_advantage: false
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
  total_steps: 12500000
  torch_threads: 1
  final_eval_episodes: 300
