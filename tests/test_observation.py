"""The observation layout: its documentation, its bounds and its values."""

from __future__ import annotations

import numpy as np
import pytest

import dronesearch.envs.observation as observation
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.observation import build_observations, feature_index, observation_layout


def doc_table() -> list[tuple[int, str, float, float]]:
    """Rows (index, name, min, max) of the reST table in the module docstring."""
    lines = observation.__doc__.splitlines()
    rules = [i for i, line in enumerate(lines) if line.startswith("=====")]
    assert len(rules) == 3, "the docstring should hold one simple reST table"
    rows = []
    for line in lines[rules[1] + 1 : rules[2]]:
        index, name, low, high, *_ = line.split()
        rows.append((int(index), name, float(low), float(high)))
    return rows


def test_docstring_table_agrees_with_the_layout():
    layout = observation_layout(WorldConfig())
    assert doc_table() == [(s.index, s.name, s.low, s.high) for s in layout]


def test_docstring_names_the_time_and_coverage_features():
    cfg = WorldConfig(observation={"features": ["paper", "time", "coverage"]})
    layout = observation_layout(cfg)
    rows, cols = cfg.grid_shape
    names = [s.name for s in layout]
    assert names[12] == "battery_left" and "``battery_left`` in [0, 1]" in observation.__doc__
    assert names[13:] == [f"coverage_r{r}_c{c}" for r in range(rows) for c in range(cols)]
    assert "``coverage_r{row}_c{col}``" in observation.__doc__
    assert len(layout) == 12 + 1 + 12 * 9


def test_groups_follow_the_config_order():
    cfg = WorldConfig(observation={"features": ["time", "paper"]})
    assert feature_index(cfg, "battery_left") == 0 and feature_index(cfg, "x") == 1
    with pytest.raises(KeyError, match="coverage_r0_c0"):
        feature_index(cfg, "coverage_r0_c0")


def test_values_at_the_corner_start():
    cfg = WorldConfig(observation={"features": ["paper", "time", "coverage"]})
    w = BatchedSearchWorld(cfg, 2, seed=0)
    obs = w.reset(seed=0)
    assert obs.shape == (2, 3, w.obs_dim) and obs.dtype == np.float32
    o = obs[0, 0]
    i = {s.name: s.index for s in observation_layout(cfg)}
    diag = np.arctan2(45.0, 60.0)
    assert o[i["x"]] == pytest.approx(3 / 60) and o[i["y"]] == pytest.approx(3 / 45)
    assert o[i["yaw_cos"]] == pytest.approx(np.cos(diag)) and o[i["speed"]] == 0.0
    assert o[i["wall_west"]] == pytest.approx(0.3) and o[i["wall_south"]] == pytest.approx(0.3)
    assert o[i["wall_east"]] == 1.0 and o[i["wall_north"]] == 1.0  # capped at 10 m
    assert o[i["found_fraction"]] == 0.0 and o[i["battery_left"]] == 1.0
    assert o[i["coverage_r1_c1"]] == 1.0  # centre (7.5, 7.5): ahead, within range
    assert o[i["coverage_r0_c0"]] == 0.0  # centre (2.5, 2.5): behind the camera
    assert o[i["coverage_r8_c11"]] == 0.0


def test_found_fraction_and_battery_after_steps():
    cfg = WorldConfig(max_steps=10, observation={"features": ["paper", "time"]})
    w = BatchedSearchWorld(cfg, 1, seed=0, autoreset=False)
    w.found[0, :2] = True
    r = w.step(np.full((1, 3), 4))
    assert r.obs[0, :, 11] == pytest.approx([2 / 3] * 3)
    assert r.obs[0, :, 12] == pytest.approx([0.9] * 3)


def test_observations_of_a_subset_of_worlds_match_the_full_build():
    cfg = WorldConfig(observation={"features": ["paper", "time", "coverage"]})
    w = BatchedSearchWorld(cfg, 5, seed=1)
    rng = np.random.default_rng(0)
    for _ in range(20):
        w.step(rng.integers(0, 6, size=(5, 3)))
    full = build_observations(w)
    idx = np.array([3, 1])
    assert np.array_equal(build_observations(w, idx), full[idx])


def test_bounds_are_float32_and_hold_for_a_crashed_drone():
    w = BatchedSearchWorld(WorldConfig(n_drones=1), 1, seed=0, autoreset=False)
    w.pos[:] = [[[0.4, 20.0]]]
    r = w.step(np.array([[3]]))  # west, out of the area
    assert r.crashed[0, 0]
    assert w.obs_low.dtype == np.float32 and w.obs_high.dtype == np.float32
    assert np.all(r.obs >= w.obs_low) and np.all(r.obs <= w.obs_high)
    assert r.obs[0, 0, 0] == 0.0 and r.obs[0, 0, 7] == 0.0  # shown on the wall it crossed


def test_frontier_points_at_the_nearest_cell_this_drone_has_not_swept():
    cfg = WorldConfig(observation={"features": ["paper", "frontier"]})
    w = BatchedSearchWorld(cfg, 1, seed=0, autoreset=False)
    i = {s.name: s.index for s in observation_layout(cfg)}
    assert [s.name for s in observation_layout(cfg)][12:] == [
        "frontier_cos",
        "frontier_sin",
        "frontier_distance",
        "swept_fraction",
    ]
    assert w.coverage is not None
    w.coverage[:] = True
    w.coverage[0, 0, 5 * 12 + 7] = False  # row 5, column 7: centre (37.5, 27.5)
    w.coverage[0, 1, 0] = False  # centre (2.5, 2.5)
    w.pos[0, :] = [[32.5, 27.5], [10.0, 2.5], [30.0, 20.0]]
    o = build_observations(w)[0]
    assert o[0, [i["frontier_cos"], i["frontier_sin"]]] == pytest.approx([1.0, 0.0])
    assert o[0, i["frontier_distance"]] == pytest.approx(5.0 / 75.0)
    assert o[1, [i["frontier_cos"], i["frontier_sin"]]] == pytest.approx([-1.0, 0.0])
    assert o[1, i["frontier_distance"]] == pytest.approx(7.5 / 75.0)
    assert o[0, i["swept_fraction"]] == pytest.approx(107 / 108)
    # every cell swept: no direction, no distance
    assert o[2, i["frontier_cos"] : i["frontier_distance"] + 1] == pytest.approx([0, 0, 0])
    assert o[2, i["swept_fraction"]] == 1.0


@pytest.mark.parametrize(("target", "expected"), [("centre", (2.5, 2.5)), ("probe", (1.0, 1.0))])
def test_frontier_points_at_the_probe_with_frontier_target_probe(target, expected):
    obs = {
        "features": ["paper", "frontier"],
        "coverage_probe": "wall",
        "coverage_wall_inset_m": 1.0,
        "frontier_target": target,
    }
    cfg = WorldConfig(observation=obs)
    w = BatchedSearchWorld(cfg, 1, seed=0, autoreset=False)
    i = {s.name: s.index for s in observation_layout(cfg)}
    assert w.coverage is not None
    w.coverage[:] = True
    w.coverage[0, 0, 0] = False  # the south-west corner cell, probed at (1, 1)
    w.pos[0, 0] = [10.0, 10.0]
    o = build_observations(w)[0, 0]
    dx, dy = expected[0] - 10.0, expected[1] - 10.0
    dist = np.hypot(dx, dy)
    assert o[[i["frontier_cos"], i["frontier_sin"]]] == pytest.approx([dx / dist, dy / dist])
    assert o[i["frontier_distance"]] == pytest.approx(dist / 75.0)


def test_frontier_bearing_is_the_frontier_direction_in_the_camera_frame():
    cfg = WorldConfig(observation={"features": ["paper", "frontier", "frontier_bearing"]})
    w = BatchedSearchWorld(cfg, 1, seed=0, autoreset=False)
    i = {s.name: s.index for s in observation_layout(cfg)}
    assert w.coverage is not None
    w.coverage[:] = True
    w.coverage[0, 0, 5 * 12 + 7] = False  # centre (37.5, 27.5): due east of drone 0
    w.pos[0, :] = [[32.5, 27.5], [10.0, 2.5], [30.0, 20.0]]
    w.coverage[0, 1, 0] = False  # centre (2.5, 2.5): due west of drone 1
    # drone 0 looks north (the cell is 90 degrees to its right), drone 1 looks west (at it)
    yaw = np.array([np.pi / 2, np.pi, 0.0])
    w.yaw_cs[:, 0, :] = np.stack([np.cos(yaw), np.sin(yaw)]).astype(np.float32)
    o = build_observations(w)[0]
    bearing = [i["frontier_bearing_cos"], i["frontier_bearing_sin"]]
    assert o[0, bearing] == pytest.approx([0.0, -1.0], abs=1e-6)  # to the right: clockwise
    assert o[1, bearing] == pytest.approx([1.0, 0.0], abs=1e-6)  # in the middle of the view
    assert o[2, bearing] == pytest.approx([0.0, 0.0])  # every cell swept
    # the frontier group itself is unchanged by the bearing beside it
    alone = WorldConfig(observation={"features": ["paper", "frontier"]})
    w.cfg = alone
    assert np.array_equal(build_observations(w)[0][:, :16], o[:, :16])


def test_frontier_bearing_alone_reads_the_memory_itself():
    both = WorldConfig(observation={"features": ["paper", "frontier", "frontier_bearing"]})
    alone = WorldConfig(observation={"features": ["paper", "frontier_bearing"]})
    w = BatchedSearchWorld(both, 4, seed=2)
    rng = np.random.default_rng(1)
    for _ in range(20):
        o = w.step(rng.integers(0, 6, size=(4, 3))).obs
    w.cfg = alone
    assert np.array_equal(build_observations(w), np.concatenate([o[..., :12], o[..., 16:]], -1))


@pytest.mark.parametrize("wrap", [False, True])
def test_stagnation_counts_the_steps_since_the_drones_memory_last_grew(wrap: bool):
    """Against a recount from the memory itself: a looking drone whose swept cells did not
    grow adds a step, one whose did is at 0, a world that ends starts again at 0. The
    feature is the count over 8, capped at 1, or wrapped: the count modulo 8, over 8."""
    obs_cfg = {"features": ["paper", "stagnation"], "stagnation_steps": 8}
    cfg = WorldConfig(max_steps=40, observation={**obs_cfg, "stagnation_wrap": wrap})
    w = BatchedSearchWorld(cfg, 6, seed=4)
    i = feature_index(cfg, "steps_since_new_cell")
    assert observation_layout(cfg)[i].low == 0 and observation_layout(cfg)[i].high == 1
    assert w.coverage is not None and w.steps_since_new_cell is not None
    rng = np.random.default_rng(0)
    expected = np.zeros((6, 3))
    grew_some = stalled_long = False
    for _ in range(120):
        before = w.coverage.sum(axis=2)
        # mostly camera turns in place, so that drones stall as well as sweep
        res = w.step(rng.choice(6, size=(6, 3), p=[0.05, 0.05, 0.05, 0.05, 0.6, 0.2]))
        grew = w.coverage.sum(axis=2) > before
        looking = res.acted & ~res.crashed
        expected = np.where(grew, 0.0, expected + looking)
        expected[res.terminated | res.truncated] = 0.0  # the world reset: a new episode
        assert np.array_equal(w.steps_since_new_cell, expected)
        seen = (expected % 8) / 8 if wrap else np.minimum(expected / 8, 1)
        assert np.array_equal(res.obs[..., i], seen.astype(np.float32))
        grew_some |= bool(grew.any())
        stalled_long |= bool((expected > 8).any())
    assert grew_some and stalled_long  # both cases were exercised


@pytest.mark.parametrize("features", [["time", "frontier"], ["frontier", "frontier_bearing"]])
def test_frontier_keeps_the_coverage_memory_and_stays_in_bounds(features):
    cfg = WorldConfig(observation={"features": ["paper", *features]})
    w = BatchedSearchWorld(cfg, 4, seed=3)
    low, high = w.obs_low, w.obs_high
    rng = np.random.default_rng(0)
    swept = []
    for _ in range(60):
        obs = w.step(rng.integers(0, 4, size=(4, 3))).obs
        assert np.all(obs >= low) and np.all(obs <= high)
        swept.append(obs[..., feature_index(cfg, "swept_fraction")].mean())
    assert swept[-1] > swept[0]  # the drones sweep new cells as they fly


def test_wind_feature_shows_the_wind_over_the_commanded_speed():
    cfg = WorldConfig(
        observation={"features": ["paper", "wind"]},
        wind={"velocity_mps": [0.3, -0.1], "gust_std_mps": 0.2, "gust_time_constant_s": 5.0},
    )
    layout = observation_layout(cfg)
    assert [(s.name, s.low, s.high) for s in layout[12:]] == [
        ("wind_east", -2.0, 2.0),
        ("wind_north", -2.0, 2.0),
    ]
    assert "``wind_east`` and ``wind_north`` in [-2, 2]" in observation.__doc__
    w = BatchedSearchWorld(cfg, 4, seed=0)
    obs = w.reset(seed=0)
    for _ in range(3):
        assert np.allclose(obs[..., 12:], w.wind_mps[:, None, :] / cfg.speed_mps)
        assert not np.allclose(w.wind_mps, [0.3, -0.1])  # the gusts blow
        obs = w.step(np.full((4, 3), 4)).obs


def test_wind_feature_is_zero_without_wind_and_the_paper_layout_is_unchanged_with_wind():
    calm = BatchedSearchWorld(WorldConfig(observation={"features": ["wind"]}), 2, seed=0)
    assert np.array_equal(calm.reset(seed=0), np.zeros((2, 3, 2), dtype=np.float32))
    windy = WorldConfig(wind={"velocity_mps": [0.5, 0.0]})
    assert observation_layout(windy) == observation_layout(WorldConfig())
