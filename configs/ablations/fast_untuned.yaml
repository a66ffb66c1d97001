# fast.yaml before the issue-9 study (kept for the ablation in docs/REPRODUCTION.md): SB3's
# learning rate 7e-4 (constant), entropy 0.01, plain n-step returns (gae_lambda 1.0), raw
# advantages, and a 12.5 M world-step budget (about 10 minutes on 2 cores).
name: fast_untuned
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
  n_steps: 32
  gamma: 0.99
  gae_lambda: 1.0
  ent_coef: 0.01
  vf_coef: 1.0
  max_grad_norm: 0.5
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
  # machine. 12.5 M world-steps took 597 s on the 2-core dev machine (20.9 k world-steps/s).
  total_steps: 12500000
  torch_threads: 1
  final_eval_episodes: 300
