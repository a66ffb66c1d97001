# The headline configs/fast.yaml from the issue-9 study until 2026-12-16, kept so that the
# sweeps and tables measured with it still reproduce: greedy 2637.6 +- 2.8 over seeds 0-4
# (configs/sweeps/issue9_entropy_decay.yaml). ablations/fast_no_warmup.yaml (fast.yaml until
# 2026-12-18; today's adds a learning-rate ramp) adds two things to it: the
# coverage memory probes the edge cells 1 m inside the wall (with the `frontier` features
# pointing at that probe), and the `stagnation` feature (docs/REPRODUCTION.md, "A way out of
# the loop"). This one probes every cell at its centre, so the strips along the walls can
# stay unswept in the drone's own memory. The other ablations here are written against this
# file (`base: fast_centre_probe.yaml`; fast_untuned.yaml through fast_time_only.yaml), so it
# must stay as measured.
#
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
# - a budget of 6 M world-steps.
name: fast_centre_probe
seed: 0
world:
  area_width_m: 60.0
  area_height_m: 45.0
  max_steps: 900
  n_drones: 3
  n_targets: 3
  start: corner
  observation:
    features: [paper, time, frontier]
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
