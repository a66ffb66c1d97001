# fast.yaml before the issue-9 study (kept for the ablation in docs/REPRODUCTION.md): SB3's
# learning rate 7e-4 (constant), entropy 0.01, plain n-step returns (gae_lambda 1.0), raw
# advantages, and a 12.5 M world-step budget (about 10 minutes on 2 cores). The base of the
# study configs/studies/fast_a2c.yaml, so it must stay as measured.
base: fast_time_only.yaml
name: fast_untuned
learner:
  learning_rate: 7.0e-4
  learning_rate_schedule: constant
  gae_lambda: 1.0
  ent_coef: 0.01
  normalize_advantage: false
train:
  # 12.5 M world-steps took 597 s on the 2-core dev machine (20.9 k world-steps/s).
  total_steps: 12500000
