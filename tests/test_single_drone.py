"""The single-drone Gymnasium env: checkers, registration, determinism, teammates, episode end."""

from __future__ import annotations

import warnings

import gymnasium
import matplotlib
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import dronesearch.envs  # noqa: F401  (registers DroneSearch-v0)
from dronesearch.envs.single_drone import SingleDroneEnv

SHORT = {"max_steps": 40, "area_width_m": 20.0, "area_height_m": 15.0}


def test_gymnasium_check_env_without_warnings():
    matplotlib.use("Agg")  # the checker also renders every mode, human included
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(gymnasium.make("DroneSearch-v0").unwrapped)
        features = {"features": ["paper", "time", "coverage"]}
        check_env(
            gymnasium.make("DroneSearch-v0", drone=1, observation=features, **SHORT).unwrapped
        )
    assert [str(w.message) for w in caught] == []


def test_sb3_check_env():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sb3_check_env(gymnasium.make("DroneSearch-v0").unwrapped, warn=True)
    assert [str(w.message) for w in caught] == []


def test_gymnasium_make_with_kwargs():
    e = gymnasium.make("DroneSearch-v0", n_drones=2, drone=1, render_mode="rgb_array")
    assert isinstance(e.unwrapped, SingleDroneEnv)
    assert e.unwrapped.cfg.n_drones == 2 and e.unwrapped.drone == 1
    obs, info = e.reset(seed=0)
    assert obs.shape == e.observation_space.shape == (12,) and info == {}
    assert e.action_space.n == 6
    assert e.render().shape[2] == 3
    with pytest.raises(ValueError, match="drone"):
        gymnasium.make("DroneSearch-v0", n_drones=2, drone=2)


def play(e: gymnasium.Env, seed: int, steps: int) -> list:
    rng = np.random.default_rng(seed)
    trace: list = [e.reset(seed=seed)[0]]
    for _ in range(steps):
        obs, rew, term, trunc, info = e.step(int(rng.integers(6)))
        trace += [obs, rew, term, trunc, sorted(info)]
        if term or trunc:
            trace.append(e.reset()[0])
    return trace


def test_determinism_same_seed_including_random_teammates():
    a = play(SingleDroneEnv(**SHORT), seed=4, steps=400)
    b = play(SingleDroneEnv(**SHORT), seed=4, steps=400)
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    c = play(SingleDroneEnv(**SHORT), seed=5, steps=400)
    assert any(not np.array_equal(x, y) for x, y in zip(a, c, strict=False))


class Recorder:
    """A teammate that always turns left and records its calls."""

    def __init__(self) -> None:
        self.calls: list[tuple[tuple[int, ...], bool]] = []

    def __call__(self, obs: np.ndarray, episode_start: np.ndarray) -> np.ndarray:
        self.calls.append((obs.shape, bool(episode_start[0])))
        return np.full(obs.shape[0], 4)


def test_teammate_policies_are_called_with_obs_and_episode_start():
    one, two = Recorder(), Recorder()
    e = SingleDroneEnv(drone=0, teammates={1: one, 2: two}, **SHORT)
    e.reset(seed=0)
    for _ in range(5):
        e.step(4)
    assert one.calls == two.calls == [((1, 12), True)] + [((1, 12), False)] * 4
    # Turning teammates hover: they stay at the start point.
    np.testing.assert_allclose(e.world.pos[0, 1], e.world.pos[0, 2])
    assert np.all(e.world.speed[0, 1:] == 0.0)


def test_single_callable_drives_all_teammates_and_unlisted_ones_act_randomly():
    shared = Recorder()
    e = SingleDroneEnv(drone=1, teammates=shared, **SHORT)
    e.reset(seed=0)
    e.step(4)
    assert len(shared.calls) == 2  # drones 0 and 2
    partial = Recorder()
    e = SingleDroneEnv(drone=0, teammates={2: partial}, **SHORT)
    e.reset(seed=0)
    moved = False
    for _ in range(10):
        e.step(4)
        moved |= bool(e.world.speed[0, 1] > 0)
    assert len(partial.calls) == 10 and moved  # drone 1 is a random teammate
    with pytest.raises(ValueError, match="teammates"):
        SingleDroneEnv(drone=0, teammates={0: partial})


def test_crash_of_the_controlled_drone_terminates():
    e = SingleDroneEnv(
        teammates=lambda obs, start: np.full(obs.shape[0], 4), camera={"p_miss": 1.0}
    )
    e.reset(seed=0)
    steps = 0
    term = False
    while not term and steps < 20:
        _, rew, term, trunc, info = e.step(3)  # west, from 3 m off the west wall
        steps += 1
    assert term and not trunc and steps >= 3
    assert info["crashed"] is True and rew <= -500.0
    assert "team" not in info  # the teammates are still flying


def test_world_end_terminates_or_truncates():
    hover = lambda obs, start: np.full(obs.shape[0], 5)  # noqa: E731
    e = SingleDroneEnv(teammates=hover, max_steps=15, camera={"p_miss": 1.0})
    e.reset(seed=0)
    for _ in range(15):
        _, _, term, trunc, info = e.step(4)
        assert not term
    assert trunc and info["team"]["steps"] == 15 and info["team"]["targets_found"] == 0
    # All targets in view at once, found on the first step: termination.
    e = SingleDroneEnv(
        teammates=hover, n_targets=1, camera={"fov_deg": 360.0, "range_m": 500.0, "p_miss": 0.0}
    )
    e.reset(seed=0)
    _, rew, term, trunc, info = e.step(4)
    assert term and not trunc and info["team"]["success"] is True
    assert rew == pytest.approx(900.0 - 0.1)


@pytest.mark.parametrize("action", [6, -1, np.nan, 1.5, np.array([1, 2])])
def test_bad_action_raises_naming_the_drone(action):
    e = SingleDroneEnv(drone=2)
    e.reset(seed=0)
    with pytest.raises(ValueError, match="drone_2"):
        e.step(action)


def test_bad_teammate_action_raises_naming_the_teammate():
    e = SingleDroneEnv(
        drone=0, teammates={1: lambda o, s: np.array([9]), 2: lambda o, s: np.array([0])}
    )
    e.reset(seed=0)
    with pytest.raises(ValueError, match="drone_1"):
        e.step(0)
