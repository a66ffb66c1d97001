# ablations/fast_centre_probe.yaml (fast.yaml until 2026-12-16) plus the `stagnation`
# feature: the steps since the drone's own memory last gained a cell, / 100, capped at 1
# (issue 9, docs/REPRODUCTION.md "A way out of the loop"). A greedy drone whose observation
# repeats goes round the same loop for ever; this value grows while it does, so what it sees
# changes and the policy can learn to leave. Own memory only: still DA2C. Everything else,
# the 6 M world-step budget included, is that config's.
#   dronesearch sweep configs/sweeps/issue9_stagnation_centre.yaml --workers 2   (five seeds)
name: fast_stagnation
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
