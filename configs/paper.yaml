# The paper's Table I (Yehoshua et al., DA2C): one world, 3 drones, 3 targets, 500 episodes.
# Where the paper is silent we say what we chose and why.
name: paper
seed: 0
world:
  area_width_m: 60.0
  area_height_m: 45.0
  max_steps: 900            # T_max: battery of 900 s at 1 s per step
  n_drones: 3
  n_targets: 3
  start: corner
  noise:                    # Table I gives 0.1 with no unit; we read radians and m/s
    direction_std_rad: 0.1
    speed_std_mps: 0.1
    yaw_std_rad: 0.1
  camera:
    fov_deg: 60.0
    range_m: 10.0
    p_miss: 0.05
  observation:
    features: [paper]
learner:
  algo: A2C
  sharing: independent
  learning_rate: 1.0e-4     # eta
  n_steps: 32               # mini-batch m
  gamma: 0.99
  gae_lambda: 1.0           # plain n-step return, as Algorithm 2
  ent_coef: 0.001           # lambda_H (lambda_pi = 1 is implicit in SB3's loss)
  vf_coef: 1.0              # lambda_v
  # Not in the paper: SB3's A2C defaults (docs/results/table1-settings.md, "Learner options
  # the paper leaves open"; configs/sweeps/paper/learner_*.yaml vary them).
  optimizer: null           # null: RMSprop (use_rms_prop's default, as A3C); adam | sgd
  loss_reduction: mean      # each loss term averaged over the batch; sum: Algorithm 2's
  max_grad_norm: 0.5        # gradient clipping; null: none
  reward_scale: 1.0         # the paper trains on raw rewards
  policy_kwargs:
    net_arch: {pi: [200, 100], vf: [200, 100]}   # separate actor and critic
    activation_fn: relu
train:
  n_worlds: 1
  total_episodes: 500
