"""The PettingZoo face: API conformance, determinism, agents leaving for good, AEC form."""

from __future__ import annotations

import warnings

import matplotlib
import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.drone_search_v0 import DroneSearchParallelEnv, env, parallel_env

# Short episodes so that 1000 steps cross many resets.
SHORT = {"max_steps": 40, "area_width_m": 20.0, "area_height_m": 15.0}


def test_parallel_api_test_passes_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(parallel_env(**SHORT), num_cycles=1000)
        parallel_api_test(parallel_env(n_drones=1, start="random"), num_cycles=200)


def test_pettingzoo_seed_test_passes():
    parallel_seed_test(lambda: parallel_env(**SHORT))


def test_metadata_agents_and_cached_spaces():
    e = parallel_env(n_drones=4)
    assert e.metadata["name"] == "drone_search_v0"
    assert set(e.metadata["render_modes"]) == {"rgb_array", "human"}
    assert e.possible_agents == ["drone_0", "drone_1", "drone_2", "drone_3"]
    obs, infos = e.reset(seed=0)
    assert e.agents == e.possible_agents
    for agent in e.possible_agents:
        assert e.observation_space(agent) is e.observation_space(agent)
        assert e.action_space(agent) is e.action_space(agent)
        assert obs[agent] in e.observation_space(agent)
        assert infos[agent] == {}


def rollout(e: DroneSearchParallelEnv, seed: int, steps: int) -> tuple[list, int]:
    """Random play from a seeded rng; resets without a seed when every agent is gone."""
    rng = np.random.default_rng(seed)
    obs, _ = e.reset(seed=seed)
    trace: list = [("reset", obs)]
    resets = 0
    for _ in range(steps):
        actions = {a: int(rng.integers(6)) for a in e.agents}
        out = e.step(actions)
        trace.append(out)
        if not e.agents:
            obs, _ = e.reset()
            trace.append(("reset", obs))
            resets += 1
    return trace, resets


def assert_same(x, y):
    if isinstance(x, dict):
        assert x.keys() == y.keys()
        for k in x:
            assert_same(x[k], y[k])
    elif isinstance(x, tuple | list):
        assert len(x) == len(y)
        for u, v in zip(x, y, strict=True):
            assert_same(u, v)
    elif isinstance(x, np.ndarray):
        np.testing.assert_array_equal(x, y)
    elif isinstance(x, float) and np.isnan(x):
        assert np.isnan(y)
    else:
        assert x == y


def test_two_envs_one_seed_identical_1000_steps_across_resets():
    a, resets = rollout(parallel_env(**SHORT), seed=7, steps=1000)
    b, _ = rollout(parallel_env(**SHORT), seed=7, steps=1000)
    assert resets >= 10  # the comparison covers many episodes, not one
    assert_same(a, b)
    c, _ = rollout(parallel_env(**SHORT), seed=8, steps=1000)
    with pytest.raises(AssertionError):
        assert_same(a, c)


def test_reset_with_seed_replays_the_episode():
    e = parallel_env(**SHORT)
    first, _ = rollout(e, seed=3, steps=60)
    again, _ = rollout(e, seed=3, steps=60)
    assert_same(first, again)


def test_crashed_drone_leaves_agents_and_never_returns():
    # p_miss = 1: no target is ever found, so only the crash can end drone_0's episode.
    e = parallel_env(n_targets=1, camera={"p_miss": 1.0}, max_steps=80)
    e.reset(seed=0)
    crash_step = None
    for t in range(20):
        actions = {a: (3 if a == "drone_0" else 4) for a in e.agents}  # drone_0 flies west
        _, rew, term, trunc, info = e.step(actions)
        if term["drone_0"]:
            crash_step = t
            assert info["drone_0"]["crashed"] is True
            assert rew["drone_0"] <= -500.0
            assert not trunc["drone_0"]
            assert not term["drone_1"] and "crashed" not in info["drone_1"]
            break
    assert crash_step is not None and crash_step >= 2  # starts 3 m from the west wall
    assert "drone_0" not in e.agents and e.agents == ["drone_1", "drone_2"]
    while e.agents:
        # An action for the crashed drone is ignored, as PettingZoo wrappers may send one.
        obs, rew, term, trunc, info = e.step({**dict.fromkeys(e.agents, 4), "drone_0": 1})
        assert "drone_0" not in e.agents
        assert "drone_0" not in obs and "drone_0" not in rew and "drone_0" not in info
    assert all(trunc.values())  # the others hovered until the step limit
    assert info["drone_1"]["team"]["crashes"] == 1
    with pytest.raises(ValueError, match="reset"):
        e.step({})


def test_team_stats_at_episode_end_match_the_rewards():
    e = parallel_env(**SHORT, n_targets=2)
    rng = np.random.default_rng(1)
    for seed in range(5):
        e.reset(seed=seed)
        shared = 0.0
        drone_steps = crashes = 0
        while e.agents:
            live = list(e.agents)
            _, rew, _, _, info = e.step({a: int(rng.integers(6)) for a in live})
            first_crashed = bool(info[live[0]].get("crashed"))
            shared += rew[live[0]] + 0.1 + 500.0 * first_crashed  # strip its individual part
            drone_steps += len(live)
            crashes += sum(bool(i.get("crashed")) for i in info.values())
        team = info[live[0]]["team"]
        assert team["crashes"] == crashes
        assert shared == pytest.approx(900.0 * team["targets_found"])
        # The paper's team return: 900 per target - 0.1 per operative drone-step - 500 per crash.
        expected = 900.0 * team["targets_found"] - 0.1 * drone_steps - 500.0 * crashes
        assert team["team_return"] == pytest.approx(expected)
        assert all("drone_return" in info[a] for a in live)


@pytest.mark.parametrize(
    ("action", "match"),
    [
        (6, "drone_1"),
        (-1, "drone_1"),
        (float("nan"), "drone_1"),
        (2.5, "drone_1"),
        ("x", "drone_1"),
    ],
)
def test_bad_action_raises_naming_the_drone(action, match):
    e = parallel_env()
    e.reset(seed=0)
    with pytest.raises(ValueError, match=match):
        e.step({"drone_0": 0, "drone_1": action, "drone_2": 0})


def test_missing_or_unknown_agent_raises():
    e = parallel_env()
    e.reset(seed=0)
    with pytest.raises(ValueError, match="drone_2"):
        e.step({"drone_0": 0, "drone_1": 0})
    with pytest.raises(ValueError, match="drone_9"):
        e.step({"drone_0": 0, "drone_1": 0, "drone_2": 0, "drone_9": 0})


def test_config_object_dict_and_overrides():
    cfg = WorldConfig(n_drones=2)
    assert parallel_env(config=cfg).cfg is cfg
    e = parallel_env(config={"n_drones": 2}, camera={"fov_deg": 90.0})
    assert e.cfg.n_drones == 2 and e.cfg.camera.fov_deg == 90.0 and e.cfg.camera.range_m == 10.0
    with pytest.raises(ValueError, match="n_drones"):
        parallel_env(n_drones=0)
    with pytest.raises(ValueError, match="render_mode"):
        parallel_env(render_mode="ascii")


def test_aec_wrapper_passes_api_test():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        api_test(env(**SHORT), num_cycles=300)
    aec = env(**SHORT)
    aec.reset(seed=0)
    assert aec.agent_selection == "drone_0"
    assert aec.observe("drone_1").shape == (12,)


def test_aec_dead_turn_takes_none_and_refuses_an_action_naming_the_parallel_form():
    """Drone 0 flies west into the wall; on its dead turn an action is refused, None is not."""
    aec = env(**SHORT)
    aec.reset(seed=0)
    for _ in range(40):
        agent = aec.agent_selection
        if aec.terminations[agent]:
            break
        aec.step(3 if agent == "drone_0" else 4)  # west; the others turn the camera
    assert agent == "drone_0" and aec.terminations[agent]
    with pytest.raises(ValueError, match=r"drone_0 is done .*step\(None\).*parallel_env\(\)"):
        aec.step(1)
    aec.step(None)  # PettingZoo's dead step retires it
    assert "drone_0" not in aec.agents and aec.agents == ["drone_1", "drone_2"]


def test_render_modes():
    e = parallel_env(render_mode="rgb_array", show_coverage=True)
    e.reset(seed=0)
    frame = e.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert parallel_env().render() is None
    matplotlib.use("Agg")
    human = parallel_env(render_mode="human", **SHORT)
    human.reset(seed=0)
    human.step(dict.fromkeys(human.agents, 1))
    human.close()
