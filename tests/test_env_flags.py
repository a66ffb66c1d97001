"""Episode flags every wrapper understands, black death, max_cycles, render(mode), the state."""

from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import api_test, parallel_api_test, state_test

import dronesearch.envs  # noqa: F401  (registers DroneSearch-v0)
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.drone_search_v0 import env, parallel_env
from dronesearch.envs.single_drone import SingleDroneEnv
from dronesearch.envs.state import state_bounds, state_layout

# No noise, no detection: drone_0 flying west from x = 3 m leaves the area on step 4.
QUIET = {
    "noise": {"direction_std_rad": 0.0, "speed_std_mps": 0.0, "yaw_std_rad": 0.0},
    "camera": {"p_miss": 1.0},
}
SHORT = {"max_steps": 40, "area_width_m": 20.0, "area_height_m": 15.0}


def west_and_hover(agents):
    return {a: (3 if a == "drone_0" else 4) for a in agents}


def test_time_limit_step_truncates_every_drone_in_play_a_crash_too():
    e = parallel_env(max_steps=4, **QUIET)
    e.reset(seed=0)
    for _ in range(3):
        _, _, term, trunc, _ = e.step(west_and_hover(e.agents))
        assert not any(term.values()) and not any(trunc.values())
    _, _, term, trunc, info = e.step(west_and_hover(e.agents))
    assert term == {"drone_0": True, "drone_1": False, "drone_2": False}
    assert all(trunc.values()) and info["drone_0"]["crashed"] is True
    # RLlib's ParallelPettingZooEnv: __all__ = all(...) over the agents of the step.
    assert all(trunc.values()) and e.agents == []


def test_termination_on_the_time_limit_step_is_also_a_truncation():
    found = {"camera": {"fov_deg": 360.0, "range_m": 500.0, "p_miss": 0.0}}
    e = parallel_env(max_steps=1, n_targets=1, **found)
    e.reset(seed=0)
    _, _, term, trunc, info = e.step(dict.fromkeys(e.agents, 4))
    assert all(term.values()) and all(trunc.values())
    assert info["drone_1"]["team"]["success"] is True


def test_single_drone_env_truncation_agrees_with_time_limit():
    e = SingleDroneEnv(max_steps=4, teammates=lambda o, s: np.full(o.shape[0], 4), **QUIET)
    e.reset(seed=0)
    for _ in range(3):
        assert e.step(3)[2:4] == (False, False)
    _, _, term, trunc, info = e.step(3)
    assert term and trunc and info["crashed"] is True  # as gymnasium's TimeLimit says


def test_gymnasium_make_time_limit_and_the_env_agree():
    hover = {"teammates": lambda o, s: np.full(o.shape[0], 4)}
    e = gymnasium.make("DroneSearch-v0", max_steps=4, max_episode_steps=4, **hover, **QUIET)
    e.reset(seed=0)
    flags = [e.step(3)[2:4] for _ in range(4)]
    assert flags == [(False, False)] * 3 + [(True, True)]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(gymnasium.make("DroneSearch-v0"))
    assert [str(w.message) for w in caught if "unwrapped" not in str(w.message)] == []


def test_black_death_keeps_crashed_drones_until_the_end():
    e = parallel_env(max_steps=10, black_death=True, **QUIET)
    e.reset(seed=0)
    for t in range(1, 11):
        acts = west_and_hover(e.agents)
        if t > 4:
            del acts["drone_0"]  # a dead drone's action may be left out
        obs, rew, term, trunc, info = e.step(acts)
        assert set(obs) == set(rew) == set(term) == set(trunc) == {"drone_0", "drone_1", "drone_2"}
        if t == 4:
            assert info["drone_0"]["crashed"] is True and rew["drone_0"] <= -500.0
        if t >= 4:
            assert not obs["drone_0"].any() and obs["drone_0"] in e.observation_space("drone_0")
        if t > 4:
            assert rew["drone_0"] == 0.0 and info["drone_0"] == ({} if t < 10 else info["drone_0"])
        if t < 10:
            assert not any(term.values()) and not any(trunc.values())
            assert e.agents == e.possible_agents
    assert term == {"drone_0": True, "drone_1": False, "drone_2": False}
    assert all(trunc.values()) and e.agents == []
    assert info["drone_0"]["team"]["crashes"] == 1 and "drone_return" in info["drone_0"]


def test_black_death_passes_pettingzoos_api_tests():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(parallel_env(black_death=True, **SHORT), num_cycles=1000)
        # The AEC test remarks on the dead drones' zero observations: that is black death.
        warnings.filterwarnings("ignore", message="Observation numpy array is all zeros")
        api_test(env(black_death=True, **SHORT), num_cycles=300)


def test_max_cycles_is_the_step_limit():
    assert parallel_env(max_cycles=7).cfg.max_steps == 7
    assert env(max_cycles=7).unwrapped.cfg.max_steps == 7
    assert parallel_env(max_cycles=7, max_steps=7).cfg.max_steps == 7
    with pytest.raises(ValueError, match="max_cycles"):
        parallel_env(max_cycles=7, max_steps=8)


def test_render_accepts_the_legacy_mode_argument():
    e = parallel_env(render_mode="rgb_array")
    e.reset(seed=0)
    assert e.render("rgb_array").ndim == 3 and e.render(None).ndim == 3
    assert parallel_env().render(None) is None
    with pytest.raises(ValueError, match="render_mode"):
        e.render("human")
    with pytest.raises(ValueError, match="render_mode"):
        e.render("ascii")


def test_state_is_the_normalized_team_and_progress():
    e = parallel_env(n_drones=2, n_targets=3)
    e.reset(seed=0)
    names = [n for n, _, _ in state_layout(e.cfg)]
    assert e.state_space.shape == (2 * 8 + 3 + 1,) == (len(names),)
    for _ in range(30):
        e.step(dict.fromkeys(e.agents, 1))  # east
    s = e.state()
    assert s.dtype == np.float32 and s in e.state_space
    w = e.world
    at = dict(zip(names, s, strict=True))
    assert at["drone_1_x"] == pytest.approx(w.pos[0, 1, 0] / 60.0)
    assert at["drone_0_yaw_sin"] == pytest.approx(w.yaw_cs[1, 0, 0])
    assert at["drone_1_operative"] == 1.0
    assert at["time_left"] == pytest.approx(1 - 30 / 900)
    assert [at[f"found_{k}"] for k in range(3)] == w.found[0].astype(float).tolist()
    oracle = parallel_env(n_drones=2, n_targets=3, oracle_state=True)
    oracle.reset(seed=0)
    assert oracle.state_space.shape == (20 + 6,)
    np.testing.assert_allclose(oracle.state()[-6:], (oracle.world.targets[0] / [60, 45]).ravel())


def test_state_is_batched_in_the_core_and_stays_in_its_bounds():
    world = BatchedSearchWorld(parallel_env(**SHORT).cfg, n_worlds=64, seed=1)
    low, high = state_bounds(world.cfg, oracle=True)
    rng = np.random.default_rng(0)
    for _ in range(200):
        world.step(rng.integers(0, 6, size=(64, 3)))
        s = world.state(oracle=True)
        assert s.shape == (64, low.size) and s.dtype == np.float32
        assert (s >= low).all() and (s <= high).all()
    assert (world.state()[:, 7::8][:, :3] == world.operative).all()


def test_pettingzoo_state_test_passes():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        state_test(env(**SHORT), parallel_env(**SHORT))
