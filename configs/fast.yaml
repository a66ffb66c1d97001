# The paper's method (DA2C: an independent SB3 A2C per drone, separate 200-100 ReLU actor and
# critic) in the paper's world, with what makes it learn well and fast on a CPU:
# - 64 parallel worlds stepped in lockstep (each drone's model sees 64 x 32 samples per update:
#   2.7x the throughput of 16 worlds and steadier gradients);
# - training rewards x 0.01 (reported team returns stay in the paper's units): with raw
#   rewards (+900 per target, -500 per crash) the critic cannot fit returns in the thousands
#   and the drones collapse into turning in place (see docs/LOCKSTEP.md);
# - the learner settings of the issue-9 study (configs/studies/fast_a2c.yaml, trial 2 of 22,
#   docs/REPRODUCTION.md): learning rate 2.88e-3 decaying linearly to 0 over the budget,
#   entropy weight 0.0128, GAE lambda 0.98, normalised advantages (the paper: lr 1e-4,
#   entropy 0.001, no GAE), with the entropy weight decaying linearly to 0 over the budget
#   (a sharp policy at the end: with a constant weight some seeds' greedy teams fall far
#   behind their sampled ones, configs/ablations/fast_constant_entropy.yaml);
# - the `time` feature (battery left) and the `frontier` features (the direction and distance
#   to the nearest cell of the drone's OWN coverage memory it has not swept yet, and the share
#   it has swept): a drone can search closed-loop where its clock-keyed path left a gap.
#   Own memory only: no drone sees another's (no communication), so this is still DA2C;
#   with paper + time alone the greedy team misses a target in one episode of five
#   (configs/ablations/fast_time_only.yaml, docs/REPRODUCTION.md);
# - the coverage memory's edge cells probed 1 m inside the wall, and the `frontier` features
#   pointing at that probe: a cell along a wall counts as swept only once the drone has flown
#   close enough to see a target there (probed at its centre, the strips along the walls stay
#   open and the drones do not go back for the targets in them:
#   configs/ablations/fast_centre_probe.yaml, 2637.6 greedy over five seeds);
# - the `stagnation` feature: the steps since the drone's own memory last gained a cell, / 200,
#   capped at 1. A greedy drone whose observation repeats goes round the same loop for ever;
#   this value grows while it does, so what it sees changes (with the inset memory alone:
#   2588.0, configs/ablations/fast_wall_inset.yaml; saturating at 100 steps: 2649.4, at 50:
#   2616.5 on seed 0). Own memory only: still DA2C;
# - the learning rate ramped in linearly from 0 over the first 15% of the budget, then
#   decaying as above: the crash lock (a drone trained into a wall crash it never unlearns,
#   about one seed in ten without the ramp, ablations/fast_no_warmup.yaml) forms in the first
#   million world-steps, while the rate is at its largest and the critic knows nothing yet;
#   with the ramp no drone of 46 trials locked (docs/REPRODUCTION.md "Ramping the learning
#   rate in"). Plain DA2C: only the schedule changes;
# - a budget of 6 M world-steps: 286-294 s of training per seed, one at a time, on a 2-core
#   AMD EPYC machine (configs/sweeps/goal1_alone.yaml; `dronesearch demo` trains 4.5 M);
# - from 4 drones on, 2 M world-steps per drone (train.total_steps_by_team_size: 8 M for 4,
#   10 M for 5, 12 M for 6). At 6 M a greedy drone of a larger team parks (turns its camera in
#   place) in late states that few training episodes reach, and the team misses a target:
#   4 and 5 drones were at 96.6% and 97.3% of the scripted sweep greedy, 99.5-99.6% sampled
#   (configs/sweeps/issue9_team_budget.yaml, docs/REPRODUCTION.md "A budget that grows with
#   the team"). 2 and 3 drones keep 6 M.
# Greedy 2650.1 +- 11.9 over seeds 0-4, every seed 2636.6-2663.2, no crash
# (configs/sweeps/goal1_alone.yaml, the same runs as issue9_lr_warmup_3x3.yaml); without the
# ramp 2653.6 +- 8.0. At every team size 2-6 and target count 2-6, 3 seeds
# (configs/sweeps/fig7_team_size.yaml and fig8_targets.yaml train these runs), learned / sweep
# greedy 98.6-99.6% (5 drones the closest), sampling the actions 98.9-99.7%.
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
  # A budget that grows with the team (goal 2): a key of world.n_drones replaces total_steps.
  total_steps_by_team_size: {4: 8000000, 5: 10000000, 6: 12000000}
  torch_threads: 1
  final_eval_episodes: 300
