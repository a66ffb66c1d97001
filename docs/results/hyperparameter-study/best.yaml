# Best trial of study fast_a2c: trial 2, objective 2424.762 (mean team return of the learned team over the study's seeds).
# Train it with: dronesearch train best.yaml
# Sampled values:
#   learner.learning_rate: 0.002879266454764845
#   learner.learning_rate_schedule: linear
#   learner.ent_coef: 0.012753587494007596
#   learner.ent_coef_final: None
#   learner.n_steps: 32
#   learner.gae_lambda: 0.98
#   learner.normalize_advantage: True
#   train.n_worlds: 64
#   learner.policy_kwargs.net_arch: {'pi': [200, 100], 'vf': [200, 100]}
name: fast_a2c
seed: 1
world:
  area_width_m: 60.0
  area_height_m: 45.0
  dt_s: 1.0
  max_steps: 900
  n_drones: 3
  n_targets: 3
  start: corner
  start_margin_m: 3.0
  speed_mps: 1.0
  yaw_step_deg: 30.0
  noise:
    direction_std_rad: 0.1
    speed_std_mps: 0.1
    yaw_std_rad: 0.1
  camera:
    fov_deg: 60.0
    range_m: 10.0
    p_miss: 0.05
    range_noise_std_m: 0.3
    bearing_noise_std_deg: 2.0
  reward:
    target_found: 900.0
    step_cost: 0.1
    crash_penalty: 500.0
  observation:
    features:
    - paper
    - time
    coverage_cell_m: 5.0
    wall_distance_cap_m: 10.0
learner:
  algo: A2C
  sharing: independent
  reward_scale: 0.01
  normalize_reward: false
  learning_rate: 0.002879266454764845
  learning_rate_schedule: linear
  learning_rate_final_fraction: 0.0
  n_steps: 32
  gamma: 0.99
  gae_lambda: 0.98
  ent_coef: 0.012753587494007596
  ent_coef_final: null
  vf_coef: 1.0
  max_grad_norm: 0.5
  normalize_advantage: true
  use_rms_prop: true
  optimizer: null
  rms_prop_eps: 1.0e-05
  adam_eps: 1.0e-05
  loss_reduction: mean
  n_epochs: 10
  batch_size: 64
  clip_range: 0.2
  policy_kwargs:
    net_arch:
      pi:
      - 200
      - 100
      vf:
      - 200
      - 100
    activation_fn: relu
    ortho_init: true
baselines:
  wall_margin_m: 1.0
  safe_wall_sigmas: 6.0
  sweep_wall_margin_m: 1.0
  sweep_lateral_tolerance_m: 0.6
  sweep_yaw_tolerance_deg: 20.0
  sweep_corner_looks: true
train:
  n_worlds: 64
  total_episodes: null
  total_steps: 3000000
  time_budget_s: null
  checkpoint_every_steps: 100000
  keep_checkpoints: 3
  torch_threads: 1
  teammates: {}
  final_eval_episodes: 300
  tensorboard: true
eval:
  episodes: 500
  n_worlds: 100
  deterministic: true
  seed: 12345
  policies:
  - learned
  - random
  - wall_avoiding
  - sweep
