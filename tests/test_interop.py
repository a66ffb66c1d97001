"""The envs with the real clients: SuperSuit + SB3, TorchRL, Gymnasium's vector modes and its
``RecordVideo`` (MoviePy), SB3's ``SubprocVecEnv``, PettingZoo's ``max_cycles_test``, and RLlib
when it is installed.

Marked ``interop``: ``pytest -m interop`` runs them (ECOSYSTEM.md has the recipes); a client
that is not installed skips its tests. RLlib's are also ``slow`` (Ray starts in seconds).
"""

from __future__ import annotations

import functools
import types
import warnings

import gymnasium
import numpy as np
import pytest

import dronesearch.envs  # noqa: F401  (registers DroneSearch-v0)
from dronesearch.envs import drone_search_v0

pytestmark = pytest.mark.interop

SMALL = {"max_steps": 60, "area_width_m": 20.0, "area_height_m": 15.0}


def supersuit_vec(n_envs: int, seed: int = 0):
    """``n_envs`` PettingZoo envs as one SB3 VecEnv of 3 x n_envs drone slots (SuperSuit)."""
    ss = pytest.importorskip("supersuit")
    from stable_baselines3.common.vec_env import VecMonitor

    par = drone_search_v0.parallel_env(black_death=True, **SMALL)
    venv = ss.concat_vec_envs_v1(
        ss.pettingzoo_env_to_vec_env_v1(par), n_envs, num_cpus=0, base_class="stable_baselines3"
    )
    venv.venv.reset(seed=seed)  # SuperSuit's SB3 wrapper has no seed(): seed the inner envs
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="The `render_mode` attribute")
        return VecMonitor(venv)


@pytest.fixture
def one_torch_thread():
    """Small MLPs on few cores: torch's own threads only add waiting."""
    import torch

    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)


def test_supersuit_vectorizes_black_death_drones_for_sb3_ppo(one_torch_thread):
    from stable_baselines3 import PPO

    venv = supersuit_vec(2)
    assert venv.num_envs == 6
    venv.reset()
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(300):
        _, _, dones, _ = venv.step(rng.integers(0, 6, venv.num_envs))
        # The three drones of one world end together: no drone-level phantom episodes.
        assert (dones.reshape(2, 3) == dones.reshape(2, 3)[:, :1]).all()
        ends += int(dones.sum())
    assert ends >= 6
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=96, n_epochs=2, device="cpu")
    model.learn(2000)
    assert model.num_timesteps >= 2000
    lengths = [ep["l"] for ep in model.ep_info_buffer]
    assert lengths and max(lengths) <= SMALL["max_steps"]


def test_torchrl_wrapper_masks_crashed_drones_and_returns_the_state():
    pytest.importorskip("torchrl")
    from torchrl.envs.libs.pettingzoo import PettingZooWrapper
    from torchrl.envs.utils import check_env_specs

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="PettingZoo in TorchRL is tested")
        env = PettingZooWrapper(
            drone_search_v0.parallel_env(**SMALL),
            use_mask=True,
            done_on_any=False,
            return_state=True,
            seed=0,
        )
    assert env.group_map == {"drone": ["drone_0", "drone_1", "drone_2"]}
    check_env_specs(env)
    td = env.rollout(300, break_when_any_done=False)
    state = td["next", "state"]
    assert state.shape == (300, 28) and env.observation_spec["state"].is_in(state)
    mask = td["next", "drone", "mask"]
    assert not mask.all()  # crashed drones are masked out until their episode ends
    done = td["next", "done"].squeeze(-1)
    assert int(done.sum()) >= 1 and bool(td["next", "drone", "done"][done].all())


@pytest.mark.parametrize("mode", ["sync", "async"])
def test_make_vec_modes_agree_with_the_vector_entry_point(mode):
    """One world: B single envs (next-step autoreset) = the batched env (same-step)."""
    batched = gymnasium.make_vec("DroneSearch-v0", num_envs=1, **SMALL)
    wrapped = gymnasium.make_vec("DroneSearch-v0", num_envs=1, vectorization_mode=mode, **SMALL)
    try:
        np.testing.assert_array_equal(batched.reset(seed=4)[0], wrapped.reset(seed=4)[0])
        rng = np.random.default_rng(0)
        episodes = 0
        for _ in range(300):
            a = rng.integers(0, 6, 1)
            obs_b, rew_b, term_b, trunc_b, info_b = batched.step(a)
            obs_w, rew_w, term_w, trunc_w, _ = wrapped.step(a)
            assert (rew_b[0], term_b[0], trunc_b[0]) == (rew_w[0], term_w[0], trunc_w[0])
            if term_w[0] or trunc_w[0]:
                episodes += 1
                np.testing.assert_array_equal(info_b["final_obs"][0], obs_w[0])
                obs_w, rew_w, *_ = wrapped.step(a)  # the wrapper's next-step reset
                assert rew_w[0] == 0.0
            np.testing.assert_array_equal(obs_b, obs_w)
        assert episodes >= 5
    finally:
        wrapped.close()


def test_gymnasium_record_video_writes_an_mp4_of_the_episode(tmp_path):
    """The ``video`` extra covers Gymnasium's ``RecordVideo`` (it needs MoviePy)."""
    pytest.importorskip("moviepy")
    from gymnasium.wrappers import RecordVideo

    env = gymnasium.make(
        "dronesearch.envs:DroneSearch-v0", render_mode="rgb_array", scale_px_per_m=4.0, **SMALL
    )
    env = RecordVideo(env, str(tmp_path / "videos"), name_prefix="search", fps=10)
    env.reset(seed=0)
    steps, ended = 0, False
    while not ended and steps < 8:
        _, _, terminated, truncated, _ = env.step(4)  # turn the camera: no crash
        steps, ended = steps + 1, terminated or truncated
    env.close()  # writes the episode's video
    videos = list((tmp_path / "videos").glob("search-episode-0.mp4"))
    assert len(videos) == 1 and videos[0].stat().st_size > 1000


def test_make_vec_vector_entry_point_many_worlds():
    v = gymnasium.make_vec("DroneSearch-v0", num_envs=16, vectorization_mode="vector_entry_point")
    obs, _ = v.reset(seed=0)
    assert obs.shape == (16, 12) and v.spec.id == "DroneSearch-v0"
    for _ in range(20):
        obs, *_ = v.step(v.action_space.sample())
    assert obs in v.observation_space


def test_sb3_subproc_vec_env_matches_dummy_vec_env():
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    # The workers start fresh (forkserver): the module-qualified id imports the package.
    env_id = "dronesearch.envs:DroneSearch-v0"
    made = [
        make_vec_env(env_id, n_envs=2, vec_env_cls=cls, seed=0, env_kwargs=SMALL)
        for cls in (SubprocVecEnv, DummyVecEnv)
    ]
    try:
        first = [v.reset() for v in made]
        np.testing.assert_array_equal(*first)
        rng = np.random.default_rng(0)
        dones = 0
        for _ in range(150):
            a = rng.integers(0, 6, 2)
            (o1, r1, d1, _), (o2, r2, d2, _) = (v.step(a) for v in made)
            np.testing.assert_array_equal(o1, o2)
            np.testing.assert_array_equal(d1, d2)
            np.testing.assert_array_equal(r1.astype(np.float32), r2)  # Subproc: float64
            dones += int(d1.sum())
        assert dones >= 2
    finally:
        for v in made:
            v.close()


def test_pettingzoo_max_cycles_test():
    from pettingzoo.test import max_cycles_test

    # 10 m from the walls: random actions cannot crash a drone in 4 steps (the paper's 3 m
    # start can, which this test would count as a short episode).
    kw = {"start_margin_m": 10.0}
    mod = types.SimpleNamespace(
        parallel_env=functools.partial(drone_search_v0.parallel_env, **kw),
        env=functools.partial(drone_search_v0.env, **kw),
    )
    max_cycles_test(mod)


@pytest.fixture(scope="module")
def ray_local():
    """A two-CPU local Ray for RLlib (its env runner and learner run in this process)."""
    ray = pytest.importorskip("ray")
    pytest.importorskip("ray.rllib", exc_type=ImportError)  # e.g. ray without its rllib extra
    from ray.tune.registry import register_env

    def make(cfg):
        from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv

        return ParallelPettingZooEnv(drone_search_v0.parallel_env(**cfg))

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    register_env("drone_search_v0", make)
    yield
    ray.shutdown()


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore:.*Overriding environment rllib")
@pytest.mark.parametrize("sharing", ["per_drone", "shared"])
def test_rllib_ppo_iteration(ray_local, sharing, one_torch_thread):
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.multi_rl_module import MultiRLModuleSpec
    from ray.rllib.core.rl_module.rl_module import RLModuleSpec

    drones = ["drone_0", "drone_1", "drone_2"]
    policies = set(drones) if sharing == "per_drone" else {"shared"}

    def policy_of(agent_id, episode, **kw):
        return agent_id if sharing == "per_drone" else "shared"

    spec = RLModuleSpec(model_config={"fcnet_hiddens": [32]})
    config = (
        PPOConfig()
        .environment("drone_search_v0", env_config=SMALL)
        .env_runners(num_env_runners=0, rollout_fragment_length=100)
        .multi_agent(policies=policies, policy_mapping_fn=policy_of)
        .rl_module(rl_module_spec=MultiRLModuleSpec(rl_module_specs=dict.fromkeys(policies, spec)))
        .training(train_batch_size_per_learner=300, minibatch_size=100, num_epochs=1)
        .debugging(seed=0)
    )
    algo = config.build_algo()
    try:
        result = algo.train()
    finally:
        algo.stop()
    runners = result["env_runners"]
    assert runners["num_episodes"] >= 1  # RLlib saw episodes end (__all__)
    assert runners["episode_len_max"] <= SMALL["max_steps"]
    assert set(runners["module_episode_returns_mean"]) == policies
