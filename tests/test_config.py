"""World config: bad values fail at load with the key path, the value and what is allowed."""

from __future__ import annotations

from pathlib import Path

import pytest

from dronesearch.envs.config import WorldConfig
from dronesearch.experiment.config import ExperimentConfig, diff_key_paths, load_config
from dronesearch.experiment.errors import ConfigError, UserError


@pytest.mark.parametrize(
    ("override", "fragments"),
    [
        ("world.n_drone=3", ["world.n_drone", "unknown key", "did you mean 'n_drones'"]),
        ("world.camera.fov=90", ["world.camera.fov", "unknown key", "fov_deg"]),
        ("world.n_drones=abc", ["world.n_drones", "'abc'", "valid integer"]),
        ("world.n_drones=0", ["world.n_drones", "0 is not allowed", "greater than or equal to 1"]),
        ("world.noise.speed_std_mps=-1", ["world.noise.speed_std_mps", "-1", "greater than"]),
        ("world.noise.yaw_std_rad=-0.5", ["world.noise.yaw_std_rad", "-0.5", "greater than"]),
        ("world.camera.p_miss=1.5", ["world.camera.p_miss", "1.5", "less than or equal to 1"]),
        ("world.camera.p_miss=-0.1", ["world.camera.p_miss", "-0.1", "greater than or equal"]),
        ("world.start=middle", ["world.start", "'middle'", "'corner', 'random' or 'edge'"]),
        ("world.observation.features=[paper, map]", ["features.1", "'map'", "'coverage'"]),
        ("world.observation.features=[paper, paper]", ["world.observation", "must not repeat"]),
        ("world.start_margin_m=30", ["world", "start_margin_m = 30.0", "below half", "22.5 m"]),
        ("world.area_height_m=5", ["world", "start_margin_m = 3.0", "60.0 x 5.0 m", "2.5 m"]),
    ],
)
def test_bad_world_values_fail_at_load_with_path_value_and_rule(override, fragments):
    with pytest.raises(ConfigError) as err:
        load_config(None, [override])
    message = str(err.value)
    for fragment in fragments:
        assert fragment in message, (fragment, message)
    assert isinstance(err.value, UserError)  # the CLI prints it without a traceback


def test_every_problem_is_listed_at_once():
    with pytest.raises(ConfigError) as err:
        load_config(None, ["world.n_drones=0", "world.camera.p_miss=2"])
    assert "world.n_drones" in str(err.value) and "world.camera.p_miss" in str(err.value)


def test_yaml_exponent_without_a_dot_is_a_float(tmp_path):
    # PyYAML reads 1e-1 (no dot) as the *string* "1e-1"; the config must still take it.
    path = tmp_path / "c.yaml"
    path.write_text("world:\n  noise:\n    speed_std_mps: 1e-1\n  camera:\n    p_miss: 5e-2\n")
    cfg = load_config(path)
    assert cfg.world.noise.speed_std_mps == 0.1 and isinstance(cfg.world.noise.speed_std_mps, float)
    assert cfg.world.camera.p_miss == 0.05


def test_set_overrides_apply_on_top_of_the_file(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("world:\n  n_drones: 2\n  camera: {range_m: 8.0}\n")
    cfg = load_config(path, ["world.n_drones=5", "world.camera.fov_deg=90", "world.start=edge"])
    assert cfg.world.n_drones == 5 and cfg.world.camera.fov_deg == 90.0
    assert cfg.world.camera.range_m == 8.0 and cfg.world.start == "edge"


def test_defaults_are_the_papers():
    cfg = WorldConfig()
    assert (cfg.area_width_m, cfg.area_height_m, cfg.max_steps) == (60.0, 45.0, 900)
    assert (cfg.n_drones, cfg.n_targets, cfg.start, cfg.start_margin_m) == (3, 3, "corner", 3.0)
    assert (cfg.camera.fov_deg, cfg.camera.range_m, cfg.camera.p_miss) == (60.0, 10.0, 0.05)
    assert cfg.noise.direction_std_rad == cfg.noise.speed_std_mps == cfg.noise.yaw_std_rad == 0.1
    r = cfg.reward
    assert (r.target_found, r.step_cost, r.crash_penalty) == (900.0, 0.1, 500.0)
    assert cfg.grid_shape == (9, 12)
    assert cfg.max_team_return(100) == pytest.approx(2700 - 30)


def test_assignment_is_validated_too():
    cfg = WorldConfig()
    with pytest.raises(ValueError, match="p_miss"):
        cfg.camera.p_miss = 3.0


# ------------------------------------------------------------ learner options the paper leaves
def test_learner_defaults_map_to_sb3_as_before():
    from dronesearch.agents.config import LearnerConfig
    from dronesearch.agents.factory import policy_kwargs

    lc = LearnerConfig()
    assert (lc.optimizer, lc.use_rms_prop, lc.loss_reduction, lc.max_grad_norm) == (
        None,
        True,
        "mean",
        0.5,
    )
    kw = lc.sb3_kwargs()
    assert (kw["use_rms_prop"], kw["rms_prop_eps"], kw["max_grad_norm"]) == (True, 1e-5, 0.5)
    assert "loss_reduction" not in kw
    assert set(policy_kwargs(lc)) == {"net_arch", "activation_fn", "ortho_init"}


def test_entropy_schedule_reaches_its_final_value_at_its_end_fraction():
    from dronesearch.agents.config import LearnerConfig

    lc = LearnerConfig(ent_coef=0.01, ent_coef_final=0.0, ent_coef_end_fraction=0.5)
    # progress_remaining runs 1 -> 0 (SB3): half-way and after, the final weight
    assert [lc.ent_coef_at(p) for p in (1.0, 0.75, 0.5, 0.2, 0.0)] == pytest.approx(
        [0.01, 0.005, 0.0, 0.0, 0.0]
    )
    whole = LearnerConfig(ent_coef=0.01, ent_coef_final=-0.01)
    assert [whole.ent_coef_at(p) for p in (1.0, 0.5, 0.0)] == pytest.approx([0.01, 0.0, -0.01])
    assert LearnerConfig(ent_coef=0.01).ent_coef_at(0.0) == 0.01  # no schedule


@pytest.mark.parametrize(
    ("overrides", "fragments"),
    [
        (["learner.ent_coef_end_fraction=0"], ["learner.ent_coef_end_fraction", "greater than 0"]),
        (["learner.ent_coef_end_fraction=0.5"], ["ent_coef_end_fraction = 0.5", "ent_coef_final"]),
        (["learner.optimizer=adam", "learner.use_rms_prop=true"], ["optimizer", "use_rms_prop"]),
        (["learner.optimizer=rmsprop", "learner.use_rms_prop=false"], ["'rmsprop'", "false"]),
        (["learner.optimizer=adamw"], ["learner.optimizer", "'rmsprop', 'adam' or 'sgd'"]),
        (["learner.algo=PPO", "learner.optimizer=sgd"], ["optimizer is an A2C option"]),
        (["learner.algo=PPO", "learner.loss_reduction=sum"], ["loss_reduction", "A2C option"]),
        (["learner.loss_reduction=total"], ["learner.loss_reduction", "'mean' or 'sum'"]),
        (["learner.max_grad_norm=0"], ["learner.max_grad_norm", "greater than 0"]),
    ],
)
def test_bad_learner_options_fail_at_load(overrides, fragments):
    with pytest.raises(ConfigError) as err:
        load_config(None, overrides)
    for fragment in fragments:
        assert fragment in str(err.value), (fragment, str(err.value))


def test_optimizer_and_use_rms_prop_fill_each_other_and_round_trip():
    from dronesearch.experiment.config import validate_config

    for sets, name, flag in [
        ([], "rmsprop", True),
        (["learner.use_rms_prop=false"], "adam", False),
        (["learner.optimizer=adam"], "adam", False),
        (["learner.optimizer=sgd"], "sgd", False),
        (["learner.optimizer=rmsprop", "learner.use_rms_prop=true"], "rmsprop", True),
    ]:
        cfg = load_config(None, sets)
        assert (cfg.learner.optimizer_name, cfg.learner.use_rms_prop) == (name, flag), sets
        assert validate_config(cfg.to_dict()).to_dict() == cfg.to_dict()  # config.yaml reloads
    off = load_config(None, ["learner.max_grad_norm=null"])
    assert off.learner.max_grad_norm is None and off.learner.sb3_max_grad_norm() == float("inf")
    assert validate_config(off.to_dict()).learner.max_grad_norm is None


def test_paper_config_keeps_its_resolved_learner():
    """paper.yaml spells the open options out; it resolves to what it always did."""
    from pathlib import Path

    cfg = load_config(Path(__file__).resolve().parent.parent / "configs" / "paper.yaml")
    lc = cfg.learner
    assert (lc.optimizer_name, lc.use_rms_prop, lc.loss_reduction, lc.max_grad_norm) == (
        "rmsprop",
        True,
        "mean",
        0.5,
    )
    assert (lc.reward_scale, lc.policy_kwargs.ortho_init) == (1.0, True)


def test_the_world_options_beyond_the_paper_load_from_yaml(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text(
        "world:\n"
        "  targets_motion: {model: bounce, speed_mps: 0.2}\n"
        "  wind: {velocity_mps: [0.3, 0], gust_std_mps: 0.1, gust_time_constant_s: 20}\n"
        "  failures: {scheduled: [{drone: 0, step: 50}], crash_penalty: true}\n"
    )
    w = load_config(path).world
    assert w.dynamic and w.targets_motion.enabled and w.wind.enabled and w.failures.enabled
    assert w.wind.velocity_mps == (0.3, 0.0) and w.failures.scheduled[0].step == 50
    assert not WorldConfig().dynamic


def test_a_based_config_holds_only_its_changes(tmp_path):
    (tmp_path / "root.yaml").write_text(
        "name: root\nworld:\n  n_drones: 4\n  camera: {range_m: 8.0, fov_deg: 80}\n"
        "  observation: {features: [paper, time]}\n"
    )
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "mid.yaml").write_text(
        "base: ../root.yaml\nname: mid\nworld:\n  camera: {fov_deg: 90}\n"
    )
    (tmp_path / "leaf.yaml").write_text(
        "base: sub/mid.yaml\nname: leaf\nworld:\n  observation: {features: [paper]}\n"
    )
    cfg = load_config(tmp_path / "leaf.yaml", ["world.n_drones=5"])
    assert cfg.name == "leaf"
    assert cfg.world.camera.range_m == 8.0  # from root, two files up
    assert cfg.world.camera.fov_deg == 90.0  # mid changed one key of the section
    assert cfg.world.observation.features == ["paper"]  # a list replaces the base's whole
    assert cfg.world.n_drones == 5  # --set applies last
    assert "base" not in cfg.to_dict()  # the run folder keeps the resolved config


ABLATION_CHANGES = {
    "no_frontier": ["world.observation.features"],
    "no_stagnation": ["world.observation.features"],
    "centre_probe": [
        "world.observation.coverage_probe",
        "world.observation.coverage_wall_inset_m",
        "world.observation.frontier_target",
    ],
    "no_lr_warmup": ["learner.learning_rate_warmup_fraction"],
    "constant_entropy": ["learner.ent_coef_final"],
    "raw_rewards": ["learner.reward_scale"],
}


def test_every_shipped_ablation_is_fast_yaml_plus_one_change():
    # The ablation table's rows differ from the headline by one ingredient each: a file that
    # changed a second key (or a fast.yaml edit that an ablation overrides by accident) fails.
    root = Path(__file__).resolve().parents[1] / "configs"
    fast = load_config(root / "fast.yaml").to_dict()
    shipped = sorted(p.stem for p in (root / "ablations").glob("*.yaml"))
    assert shipped == sorted(ABLATION_CHANGES)
    for name, changes in ABLATION_CHANGES.items():
        ablation = load_config(root / "ablations" / f"{name}.yaml").to_dict()
        assert diff_key_paths(fast, ablation) == sorted(["name", *changes]), name


def test_the_shipped_variants_resolve_to_the_settings_their_results_name():
    root = Path(__file__).resolve().parents[1] / "configs" / "variants"
    defaults = load_config(root / "sb3_a2c_defaults.yaml")
    assert defaults.learner.learning_rate == 7.0e-4 and defaults.train.total_steps == 12_500_000
    assert defaults.world.observation.features == ["paper", "time"]
    tuned = load_config(root / "paper_time_features.yaml")
    assert diff_key_paths(defaults.to_dict(), tuned.to_dict()) == [
        "learner.ent_coef",
        "learner.gae_lambda",
        "learner.learning_rate",
        "learner.learning_rate_schedule",
        "learner.normalize_advantage",
        "name",
        "train.total_steps",
    ]


def test_a_based_config_merges_its_train_world_over_its_bases(tmp_path):
    # train.world is a partial world section: a config built on another changes one key of it
    # and keeps the rest, as it does for world itself (it is not replaced whole).
    (tmp_path / "base.yaml").write_text(
        "train:\n  world:\n    geofence_m: 1.6\n    reward: {geofence_penalty: 500}\n"
    )
    (tmp_path / "child.yaml").write_text(
        "base: base.yaml\ntrain:\n  world:\n    reward: {geofence_penalty: 50}\n"
    )
    trained = load_config(tmp_path / "child.yaml").training_world
    assert trained.geofence_m == 1.6 and trained.reward.geofence_penalty == 50.0


@pytest.mark.parametrize(
    ("override", "fragments"),
    [
        ("train.world.geofence_m=-1", ["train.world.geofence_m", "-1 is not allowed", "greater"]),
        ("train.world.geofenc=1", ["train.world.geofenc", "unknown key"]),
        ("train.world.reward.geofence_penalty=5", ["train.world", "needs a geofence"]),
        ("train.world.n_drones=2", ["train.world must keep world's team"]),
        ("train.world.observation.features=[paper, time]", ["observation layout"]),
        ("train.world.n_targets=true", ["train.world.n_targets", "a number is expected"]),
    ],
)
def test_a_bad_train_world_names_its_key_path(override, fragments):
    with pytest.raises(ConfigError) as err:
        load_config(None, [override])
    for fragment in fragments:
        assert fragment in str(err.value), (fragment, str(err.value))
    assert "(top level)" not in str(err.value)


def test_learning_rate_warmup_needs_a_step_budget_and_a_share_below_one():
    with pytest.raises(ConfigError) as err:
        load_config(None, ["learner.learning_rate_warmup_fraction=0.2"])  # episodes budget only
    assert "learner.learning_rate_warmup_fraction = 0.2" in str(err.value)
    assert "train.total_steps" in str(err.value)
    with pytest.raises(ConfigError, match=r"learner\.learning_rate_warmup_fraction"):
        load_config(None, ["learner.learning_rate_warmup_fraction=1", "train.total_steps=100"])
    cfg = load_config(None, ["learner.learning_rate_warmup_fraction=0.2", "train.total_steps=100"])
    assert cfg.learner.learning_rate_warmup_fraction == 0.2


def test_a_budget_by_team_size_replaces_total_steps_for_that_team_only():
    budgets = "train.total_steps_by_team_size={4: 8000000, 5: 10000000}"
    three = load_config(None, [budgets, "train.total_steps=6000000"])
    assert three.train.total_steps == 6_000_000  # not a key: the config's own budget
    five = load_config(None, [budgets, "world.n_drones=5"])
    assert five.train.total_steps == 10_000_000
    # The resolved config (what a run folder keeps) holds the budget alone, and loads to it.
    assert five.train.total_steps_by_team_size == {} == three.train.total_steps_by_team_size
    again = ExperimentConfig.model_validate(five.to_dict())
    assert again.train.total_steps == 10_000_000
    # A team size the map does not name resolves as without the map (old run folders and
    # sweep trials stay current).
    assert three == load_config(None, ["train.total_steps=6000000"])
    # It is a step budget, so the warm-up (a share of it) may rely on it alone.
    warm = load_config(
        None,
        [budgets, "world.n_drones=4", "learner.learning_rate_warmup_fraction=0.1"],
    )
    assert warm.train.total_steps == 8_000_000


@pytest.mark.parametrize(
    ("value", "fragments"),
    [
        ("{0: 100}", ["train.total_steps_by_team_size", "greater than or equal to 1"]),
        ("{4: 0}", ["train.total_steps_by_team_size.4", "greater than or equal to 1"]),
        ("{4: many}", ["train.total_steps_by_team_size.4", "'many'"]),
    ],
)
def test_a_bad_budget_by_team_size_names_its_key_path(value, fragments):
    with pytest.raises(ConfigError) as err:
        load_config(None, [f"train.total_steps_by_team_size={value}"])
    for fragment in fragments:
        assert fragment in str(err.value), (fragment, str(err.value))


def test_a_total_steps_set_where_the_team_budget_replaces_it_is_refused(tmp_path):
    budgets = "train.total_steps_by_team_size={4: 8000000}"
    with pytest.raises(ConfigError) as err:
        load_config(None, [budgets, "world.n_drones=4", "train.total_steps=100"])
    assert "train.total_steps = 100 would be ignored" in str(err.value)
    assert "train.total_steps_by_team_size={}" in str(err.value)
    # Another team size, or the map cleared, keeps the explicit budget.
    assert load_config(None, [budgets, "train.total_steps=100"]).train.total_steps == 100
    cleared = [budgets, "world.n_drones=4", "train.total_steps=100"]
    cleared.append("train.total_steps_by_team_size={}")
    assert load_config(None, cleared).train.total_steps == 100
    # fast.yaml's own map: a 5-drone budget set by hand is refused, not silently replaced.
    with pytest.raises(ConfigError, match="gives 5 drones 10000000"):
        load_config("configs/fast.yaml", ["world.n_drones=5", "train.total_steps=1000000"])
