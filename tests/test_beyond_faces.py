"""Moving targets, wind and failures through every face: PettingZoo, Gymnasium (single and
vector), the SB3 views, rendering, and the evaluation's results."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

import dronesearch.envs  # noqa: F401  (registers DroneSearch-v0)
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.drone_search_v0 import parallel_env
from dronesearch.envs.render import drawing
from dronesearch.envs.render.drawing import render_world
from dronesearch.envs.single_drone import SingleDroneEnv
from dronesearch.envs.vec_env import LockstepWorld
from dronesearch.envs.vector import DroneSearchVectorEnv

YAW = 4
FAIL_0_AT_5 = {"failures": {"scheduled": [{"drone": 0, "step": 5}]}}
EVERYTHING = {
    "targets_motion": {"model": "random_walk", "speed_mps": 0.2},
    "wind": {"velocity_mps": [0.05, 0.0], "gust_std_mps": 0.05},
    "failures": {"probability_per_step": 0.002},
    "observation": {"features": ["paper", "wind"]},
}


def count(frame: np.ndarray, colour: tuple[int, int, int]) -> int:
    return int(np.all(frame == colour, axis=-1).sum())


# ------------------------------------------------------------------------------ PettingZoo
def test_pettingzoo_api_test_passes_in_a_dynamic_world():
    parallel_api_test(parallel_env(max_cycles=60, **EVERYTHING), num_cycles=200)


@pytest.mark.parametrize("black_death", [False, True])
def test_pettingzoo_failed_drone_is_terminated_and_says_failed(black_death):
    env = parallel_env(black_death=black_death, **FAIL_0_AT_5)
    env.reset(seed=0)
    for _ in range(5):
        _, _, term, _, infos = env.step(dict.fromkeys(env.agents, YAW))
    assert infos["drone_0"] == {"failed": True} and "crashed" not in infos["drone_0"]
    assert term["drone_0"] is (not black_death) and not term["drone_1"]
    assert ("drone_0" in env.agents) is black_death
    while env.agents:
        _, _, _, _, infos = env.step(dict.fromkeys(env.agents, YAW))
    team = infos["drone_1"]["team"]
    assert team["failures"] == 1 and team["crashes"] == 0


def test_pettingzoo_observes_the_wind_feature():
    env = parallel_env(wind={"velocity_mps": [0.5, -0.25]}, observation={"features": ["wind"]})
    obs, _ = env.reset(seed=0)
    assert env.observation_space("drone_0").shape == (2,)
    assert np.allclose(obs["drone_2"], [0.5, -0.25])


# ------------------------------------------------------------------------------ Gymnasium
def test_single_drone_env_ends_at_its_drones_failure():
    env = gymnasium.make("DroneSearch-v0", drone=0, **FAIL_0_AT_5)
    env.reset(seed=0)
    for t in range(1, 6):
        _, _, terminated, truncated, info = env.step(YAW)
        assert terminated is (t == 5) and not truncated
    assert info["failed"] is True and "crashed" not in info
    gymnasium.utils.env_checker.check_env(
        SingleDroneEnv(max_steps=50, **EVERYTHING), skip_render_check=True
    )


def test_vector_env_resets_a_world_at_its_drones_failure():
    v = DroneSearchVectorEnv(num_envs=3, drone=0, **FAIL_0_AT_5)
    v.reset(seed=0)
    for t in range(1, 6):
        _, _, terminated, _, infos = v.step(np.full(3, YAW))
        assert terminated.all() == (t == 5)
    assert infos["final_info"]["failed"].tolist() == [True] * 3
    assert v.world.t.tolist() == [0, 0, 0]  # reset: the world goes on without this drone


# -------------------------------------------------------------------------------- SB3 views
@pytest.mark.parametrize("masked", [True, False])
def test_sb3_views_end_a_failed_drones_episode(masked):
    cfg = WorldConfig(max_steps=20, camera={"p_miss": 1.0}, **FAIL_0_AT_5)
    joint = LockstepWorld(BatchedSearchWorld(cfg, 2, seed=0), masked=masked)
    for view in joint.views:
        view.reset()
    for _ in range(5):
        for view in joint.views:
            view.step_async(np.full(2, YAW))
        out = [view.step_wait() for view in joint.views]
    _, rew, done, info = out[0]
    assert rew.tolist() == pytest.approx([-0.1, -0.1])  # no penalty by default
    if masked:  # the failure ends drone 0's own episode there
        assert done.all() and info[0]["episode"]["l"] == 5
    else:  # absorbed until the world ends, flagged as failed, not crashed
        assert not done.any() and info[0] == {"failed": True}
    assert not out[1][2].any()


# -------------------------------------------------------------------------------- rendering
def test_render_failed_crashed_trails_and_wind_apart():
    cfg = WorldConfig(
        n_drones=3,
        targets_motion={"model": "bounce", "speed_mps": 1.0},
        wind={"velocity_mps": [0.3, 0.0]},
        failures={"scheduled": [{"drone": 0, "step": 3}]},
    )
    w = BatchedSearchWorld(cfg, 1, seed=0, autoreset=False)
    w.pos[0, 1] = [0.5, 20.0]
    for _ in range(4):
        w.step(np.array([[YAW, 3, YAW]]))  # drone 1 flies west through the wall
    assert w.failed[0].tolist() == [True, False, False]
    assert not w.operative[0, 1] and not w.failed[0, 1]  # crashed
    frame = render_world(w, scale_px_per_m=10.0)
    assert count(frame, drawing.ORANGE) > 20  # the failed drone's X
    assert count(frame, drawing.TRAIL) > 10  # the targets' trails
    assert count(frame, drawing.WIND) > 10  # the wind arrow and label
    calm = BatchedSearchWorld(WorldConfig(), 1, seed=0, autoreset=False)
    plain = render_world(calm, scale_px_per_m=10.0)
    assert count(plain, drawing.ORANGE) == count(plain, drawing.TRAIL) == 0
    assert count(plain, drawing.WIND) == 0
