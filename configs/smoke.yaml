# A tiny config for tests and the demo: small area, short episodes, a few hundred steps.
name: smoke
seed: 0
world:
  area_width_m: 20.0
  area_height_m: 15.0
  max_steps: 60
  n_drones: 2
  n_targets: 2
learner:
  n_steps: 8
  learning_rate: 7.0e-4
  reward_scale: 0.01
  policy_kwargs:
    net_arch: {pi: [32, 32], vf: [32, 32]}
train:
  n_worlds: 4
  total_episodes: null
  total_steps: 400
  checkpoint_every_steps: 200
  final_eval_episodes: 8
eval:
  episodes: 8
  n_worlds: 8
