"""The per-drone SB3 views for stock SB3: seeds, indices, and no phantom episodes."""

from __future__ import annotations

import numpy as np
import pytest
from stable_baselines3 import A2C
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import VecMonitor

from dronesearch.agents.config import LearnerConfig
from dronesearch.agents.factory import make_model
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld, StepResult
from dronesearch.envs.team_vec_env import TeamVecEnv
from dronesearch.envs.vec_env import LockstepWorld

# Small area, corner start: random drones crash often while their teammates fly on.
WORLD = WorldConfig(area_width_m=12, area_height_m=12, max_steps=40, n_drones=3, n_targets=2)
BLIND = WORLD.model_copy(
    update={"camera": WORLD.camera.model_copy(update={"p_miss": 1.0})}
)  # finds nothing: no early end


def net() -> dict:
    return {"net_arch": {"pi": [8], "vf": [8]}}  # fresh: SB3 adds to the dict it is given


def joint(n_worlds: int = 4, seed: int = 0, world: WorldConfig = WORLD, **kw) -> LockstepWorld:
    return LockstepWorld(BatchedSearchWorld(world, n_worlds, seed=seed), **kw)


def play(env, steps: int, seed: int = 0) -> list:
    rng = np.random.default_rng(seed)
    trace = [env.reset()]
    for _ in range(steps):
        obs, rew, done, _ = env.step(rng.integers(0, 6, env.num_envs))
        trace += [obs, rew, done]
    return trace


def same(a: list, b: list) -> bool:
    return all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def test_seed_is_honoured_at_the_next_reset():
    env = TeamVecEnv(joint(seed=0).views)
    assert env.seed(5)[:2] == [5, 6]
    first = play(env, 60)
    env.seed(5)
    assert same(first, play(env, 60))
    other = TeamVecEnv(joint(seed=99).views)
    other.seed(5)
    assert same(first, play(other, 60))  # the seed, not the world's own, decides
    env.seed(6)
    assert not same(first, play(env, 60))
    view = joint(seed=0).views[0]
    view.seed(5)
    np.testing.assert_array_equal(view.reset(), first[0][:4])


def test_a_model_seed_reaches_a_stock_env_but_not_through_make_model():
    stock = A2C(
        "MlpPolicy", TeamVecEnv(joint(seed=0).views), n_steps=4, seed=5, policy_kwargs=net()
    )
    assert stock.env.unwrapped.views[0].joint.pending_seed == 5  # used at learn()
    lc = LearnerConfig(n_steps=4, policy_kwargs=net())
    j = joint(seed=0)
    make_model(lc, j.views[0], seed=5)
    assert j.pending_seed is None  # the coordinator's world keeps its own seed


def test_env_method_attr_and_indices_select_worlds():
    j = joint(n_worlds=4)
    view = j.views[1]
    view.reset()
    hover = np.full(4, 4)
    for _ in range(3):
        for v in j.views:
            v.step_async(hover)
        for v in j.views:
            v.step_wait()
    out = view.env_method("reset", indices=[2])
    assert len(out) == 1 and out[0][0].shape == (12,) and out[0][1] == {}
    assert j.world.t.tolist() == [3, 3, 0, 3]  # world 2 only
    np.testing.assert_array_equal(j.obs[2, 1], out[0][0])
    assert view.get_attr("t", indices=[1, 2]) == [3, 0]
    assert view.get_attr("render_mode") == [None] * 4
    assert view.get_attr("cfg", indices=0) == [WORLD]
    before = j.world.team_return.copy()
    view.set_attr("team_return", 7.0, indices=[0])
    assert j.world.team_return[0] == 7.0
    np.testing.assert_array_equal(j.world.team_return[1:], before[1:])
    with pytest.raises(ValueError, match="indices=None"):
        view.set_attr("autoreset", True, indices=[0])
    with pytest.raises(ValueError, match="indices=None"):
        view.env_method("state", indices=[0])
    assert len(view.env_method("state")) == 4
    with pytest.raises(ValueError, match="seed"):
        view.env_method("reset", seed=3, indices=[0])
    team = TeamVecEnv(j.views)
    got = team.env_method("reset", indices=[5, 9])  # slots: drone_1 in world 1, drone_2 in 1
    assert j.world.t.tolist() == [3, 0, 0, 3]
    np.testing.assert_array_equal(got[0][0], j.obs[1, 1])
    np.testing.assert_array_equal(got[1][0], j.obs[1, 2])
    assert team.get_attr("t", indices=[5, 9, 4]) == [0, 0, 3]


def monitored_episodes(masked: bool, n: int = 64) -> tuple[list, list]:
    """Episodes a stock ``VecMonitor`` counts, and the drones' real episodes."""
    j = joint(masked=masked)
    env = VecMonitor(TeamVecEnv(j.views))
    env.reset()
    rng = np.random.default_rng(0)
    counted, real = [], []
    while len(counted) < n:
        _, _, _, infos = env.step(rng.integers(0, 6, env.num_envs))
        ep = j.last.episodes
        for k in range(len(ep.get("world", ()))):
            w = int(ep["world"][k])
            real += [(d, w, float(ep["drone_returns"][k, d])) for d in range(3)]
        counted += [
            (s // 4, s % 4, float(i["episode"]["r"])) for s, i in enumerate(infos) if "episode" in i
        ]
    return counted, real


def test_vec_monitor_counts_only_real_episodes():
    counted, real = monitored_episodes(masked=False)
    assert len(counted) == len(real)
    for (d, w, r), (d2, w2, r2) in zip(sorted(counted), sorted(real), strict=True):
        assert (d, w) == (d2, w2) and r == pytest.approx(r2, abs=1e-2)  # VecMonitor sums float32
    assert min(r for _, _, r in counted) < -400  # crashes are in them
    # The coordinator's masked views are for a masking learner: a stock monitor would count
    # the silent done at the world's reset as an episode of return 0.
    counted, real = monitored_episodes(masked=True)
    assert len(counted) > len(real) and any(r == 0.0 for _, _, r in counted)


def test_evaluate_policy_sees_one_episode_per_world_episode():
    j = joint()
    env = VecMonitor(TeamVecEnv(j.views))
    model = A2C("MlpPolicy", env, n_steps=4, seed=0, policy_kwargs=net())
    rewards, lengths = evaluate_policy(model, env, n_eval_episodes=24, return_episode_rewards=True)
    assert len(rewards) == 24 and min(lengths) >= 1 and all(r != 0.0 for r in rewards)
    model.learn(64)  # stock SB3 learns on the view too


def test_a_crashed_drone_is_absorbed_until_its_world_ends():
    j = joint(n_worlds=1, world=BLIND)
    west_and_hover = {0: 3, 1: 4, 2: 4}
    for v in j.views:
        v.reset()
    crashed_at = None
    for t in range(1, 41):
        for v in j.views:
            v.step_async(np.array([west_and_hover[v.drone]]))
        out = [v.step_wait() for v in j.views]
        obs, rew, done, info = out[0]
        if info[0].get("crashed") and crashed_at is None:
            crashed_at = t
            assert rew[0] <= -500 and not done[0] and not obs[0].any()
        elif crashed_at is not None and not done[0]:
            assert rew[0] == 0.0 and not obs[0].any() and not info[0]
        if done[0]:
            break
    assert crashed_at is not None and done[0] and t == 40  # the others hovered to the limit
    assert info[0]["TimeLimit.truncated"] is False and not info[0]["terminal_observation"].any()
    assert info[0]["episode"]["l"] == 40 and info[0]["episode"]["r"] <= -500
    assert out[1][3][0]["TimeLimit.truncated"] is True  # a flying drone bootstraps


def test_a_checkpoint_leaves_out_the_config_helpers_and_an_older_one_still_resumes():
    """The camera test, stencil and builders are rebuilt from the config: a state from code
    whose helpers had other attributes (here: stand-ins with none) resumes with today's."""
    cfg = WorldConfig(observation={"features": ["paper", "time", "frontier"]})
    actions = np.random.default_rng(0).integers(0, 6, size=(30, 4, 3))

    def step(world: LockstepWorld, t: int) -> StepResult:
        for i in range(3):
            world.submit(i, actions[t, :, i])
        return world.step_if_ready(world.tick + 1)

    a = LockstepWorld(BatchedSearchWorld(cfg, 4, seed=5))
    for t in range(10):
        step(a, t)
    state = a.state_dict()
    assert not set(BatchedSearchWorld.REBUILT_FROM_CONFIG) & set(state["world"])
    stale = dict.fromkeys(("_observe", "_stencil"), object())
    b = LockstepWorld(BatchedSearchWorld(cfg, 4, seed=99))
    b.load_state_dict(dict(state, world={**state["world"], **stale}))
    for t in range(10, 30):
        ra, rb = step(a, t), step(b, t)
        assert np.array_equal(ra.obs, rb.obs) and np.array_equal(ra.rewards, rb.rewards)
