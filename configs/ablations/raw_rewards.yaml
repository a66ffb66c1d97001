# fast.yaml trained on the paper's raw rewards (+900 per target, -500 per crash) instead of
# x 0.01: the critic must fit returns in the thousands.
base: ../fast.yaml
name: raw_rewards
learner:
  reward_scale: 1.0
