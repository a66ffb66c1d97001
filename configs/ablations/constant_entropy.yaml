# fast.yaml with a constant entropy weight (0.0128) instead of one decaying to 0 over the
# budget: the policy stays soft at the end, which hurts greedy play.
base: ../fast.yaml
name: constant_entropy
learner:
  ent_coef_final: null
