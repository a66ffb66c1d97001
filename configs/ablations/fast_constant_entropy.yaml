# fast.yaml of 2026-12-15 (ablations/fast_centre_probe.yaml) with a constant entropy weight
# (kept for the ablation in docs/REPRODUCTION.md): that config decays it to 0 over the budget.
base: fast_centre_probe.yaml
name: fast_constant_entropy
learner:
  ent_coef_final: null     # a constant entropy weight (that config decays it to 0)
