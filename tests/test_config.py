"""World config: bad values fail at load with the key path, the value and what is allowed."""

from __future__ import annotations

import pytest

from dronesearch.envs.config import WorldConfig
from dronesearch.experiment.config import load_config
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
