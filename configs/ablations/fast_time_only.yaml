# fast.yaml as it was after the issue-9 study and before the frontier features (kept for the
# ablation in docs/REPRODUCTION.md): the study's learner settings with the paper's
# observation plus the time left (`features: [paper, time]`), 6 M world-steps.
# fast_untuned.yaml (and through it the study configs/studies/fast_a2c.yaml) is written
# against this file, so it must stay as measured.
base: fast_centre_probe.yaml
name: fast_time_only
world:
  observation:
    features: [paper, time]
learner:
  ent_coef_final: null     # a constant entropy weight, as the study had it
