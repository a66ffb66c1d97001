# The hyperparameter study behind fast.yaml's learner: TPE (as RL Zoo does for SB3) over
# DA2C's learner settings on variants/sb3_a2c_defaults.yaml (3 drones x 3 targets), each trial
# trained for 3 M world-steps and scored by its team acting greedily on 200 fresh episodes,
# with median pruning on 3 intermediate evaluations of 50 episodes. Results:
# docs/results/hyperparameter-study.md. About an hour on 2 cores:
#   dronesearch tune configs/studies/fast_a2c.yaml --workers 2
name: fast_a2c
description: "DA2C learner settings on variants/sb3_a2c_defaults.yaml: learning rate and schedule, entropy and its decay, n_steps, GAE, advantage normalisation, worlds, widths"
base: ../variants/sb3_a2c_defaults.yaml
overrides:
  train.total_steps: 3000000
space:
  learner.learning_rate: {type: float, low: 5.0e-4, high: 3.0e-3, log: true}
  learner.learning_rate_schedule: {type: categorical, choices: [constant, linear]}
  learner.ent_coef: {type: float, low: 0.002, high: 0.02, log: true}
  # null: a constant entropy weight; a number: linear decay from ent_coef to it
  learner.ent_coef_final: {type: categorical, choices: [null, 0.0, 0.002]}
  learner.n_steps: {type: categorical, choices: [8, 16, 32]}
  learner.gae_lambda: {type: categorical, choices: [0.9, 0.95, 0.98, 1.0]}
  learner.normalize_advantage: {type: categorical, choices: [false, true]}
  train.n_worlds: {type: categorical, choices: [64, 128, 256]}
  learner.policy_kwargs.net_arch:
    type: categorical
    choices:
      - {pi: [64, 64], vf: [64, 64]}
      - {pi: [200, 100], vf: [200, 100]}
      - {pi: [256, 256], vf: [256, 256]}
trials: 30
# Every trial trains on seed 1.
seeds: [1]
objective: {episodes: 200, deterministic: true, seed: 777}
pruning: {evaluations: 3, episodes: 50, startup_trials: 3}
sampler: {type: tpe, seed: 0}
