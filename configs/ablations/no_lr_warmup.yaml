# fast.yaml without the learning-rate ramp over the first 15% of the budget: the rate starts
# at its largest while the critic knows nothing yet.
base: ../fast.yaml
name: no_lr_warmup
learner:
  learning_rate_warmup_fraction: 0.0
