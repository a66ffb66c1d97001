"""The Gymnasium VectorEnv over the batched core: the single env, batched, step for step."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import dronesearch.envs  # noqa: F401  (registers DroneSearch-v0)
from dronesearch.envs.single_drone import SingleDroneEnv
from dronesearch.envs.vector import DroneSearchVectorEnv, fold_seed

SHORT = {"max_steps": 40, "area_width_m": 20.0, "area_height_m": 15.0}


def test_registered_spec_has_the_vector_entry_point_and_the_worlds_step_limit():
    spec = gymnasium.spec("DroneSearch-v0")
    assert spec.vector_entry_point == "dronesearch.envs.vector:DroneSearchVectorEnv"
    assert spec.max_episode_steps == 900
    v = gymnasium.make_vec("DroneSearch-v0", num_envs=3)
    assert isinstance(v, DroneSearchVectorEnv) and v.limit == 900
    assert v.metadata["autoreset_mode"] is AutoresetMode.SAME_STEP
    assert v.observation_space.shape == (3, 12) and v.single_action_space.n == 6


@pytest.mark.parametrize("outer", [None, 25])
def test_one_world_replays_gymnasium_make_step_for_step(outer):
    """Same seed, same random teammates, same autoresets: B = 1 is the single env."""
    kw = {} if outer is None else {"max_episode_steps": outer}
    vec = gymnasium.make_vec("DroneSearch-v0", num_envs=1, **SHORT, **kw)
    single = gymnasium.make("DroneSearch-v0", **SHORT, **kw)
    obs_v, _ = vec.reset(seed=3)
    obs_s, _ = single.reset(seed=3)
    rng = np.random.default_rng(0)
    episodes = truncations = 0
    for _ in range(1500):
        a = int(rng.integers(6))
        obs_v, rew, term, trunc, infos = vec.step(np.array([a]))
        obs_s, r, te, tr, info = single.step(a)
        assert (rew[0], term[0], trunc[0]) == (r, te, tr)
        if te or tr:
            episodes += 1
            truncations += tr
            assert infos["_final_obs"][0]
            np.testing.assert_array_equal(infos["final_obs"][0], obs_s)
            final = infos["final_info"]
            assert bool(final.get("crashed", [False])[0]) == info.get("crashed", False)
            assert ("team" in final and final["_team"][0]) == ("team" in info)
            obs_s, _ = single.reset()
        else:
            assert "final_obs" not in infos
        np.testing.assert_array_equal(obs_v[0], obs_s)
    assert episodes > 30 and truncations > 0


def test_many_worlds_step_batched():
    v = DroneSearchVectorEnv(num_envs=64, **SHORT)
    obs, infos = v.reset(seed=0)
    assert obs.shape == (64, 12) and obs.dtype == np.float32 and infos == {}
    rng = np.random.default_rng(1)
    ended = 0
    for _ in range(100):
        obs, rew, term, trunc, infos = v.step(rng.integers(0, 6, 64))
        assert obs in v.observation_space and rew.shape == term.shape == trunc.shape == (64,)
        done = term | trunc
        ended += int(done.sum())
        if done.any():
            np.testing.assert_array_equal(infos["_final_obs"], done)
            # A world that ended for this drone restarted: its drone is back at the start.
            np.testing.assert_array_equal(v.world.t[done], 0)
    assert ended > 64
    assert v.state().shape == (64, 3 * 8 + 3 + 1)


def test_seeds_reset_mask_and_bad_input():
    a, b = DroneSearchVectorEnv(num_envs=4), DroneSearchVectorEnv(num_envs=4)
    np.testing.assert_array_equal(a.reset(seed=5)[0], b.reset(seed=5)[0])
    acts = np.array([1, 2, 3, 0])
    np.testing.assert_array_equal(a.step(acts)[0], b.step(acts)[0])
    assert fold_seed([1, 2]) == fold_seed([1, 2]) != fold_seed([2, 1])
    a.reset(seed=[1, 2, 3, 4])
    a.teammates = dict.fromkeys(a.teammates, lambda obs, start: np.full(obs.shape[0], 4))
    for _ in range(5):
        a.step(np.full(4, 5))  # everyone hovers
    a.reset(options={"reset_mask": np.array([True, False, False, False])})
    assert a.world.t.tolist() == [0, 5, 5, 5]
    with pytest.raises(ValueError, match=r"drone_0 in world 2"):
        a.step(np.array([0, 1, 7, 0]))
    with pytest.raises(ValueError, match="shape"):
        a.step(np.array([0, 1]))
    with pytest.raises(ValueError, match="drone"):
        DroneSearchVectorEnv(num_envs=2, drone=3)
    with pytest.raises(ValueError, match="render"):
        DroneSearchVectorEnv(num_envs=2, render_mode="rgb_array")
    assert DroneSearchVectorEnv(max_episode_steps=-1, max_steps=50).limit == 50
    assert DroneSearchVectorEnv(max_episode_steps=20, max_steps=50).limit == 20


def test_teammates_see_every_world():
    calls = []

    def hover(obs, start):
        calls.append((obs.shape, start.copy()))
        return np.full(obs.shape[0], 4)

    v = DroneSearchVectorEnv(num_envs=5, teammates=hover)
    v.reset(seed=0)
    v.step(np.zeros(5, dtype=np.int64))
    assert len(calls) == 2 and calls[0][0] == (5, 12) and calls[0][1].all()
    v.step(np.zeros(5, dtype=np.int64))
    assert not calls[-1][1].any()
    np.testing.assert_array_equal(v.world.speed[:, 1:], 0.0)
    assert SingleDroneEnv().state().shape == (28,)
