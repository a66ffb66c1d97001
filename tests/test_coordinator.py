"""The lockstep Coordinator: independence, reward routing, masking, bootstrapping, resume."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
import torch as th
from stable_baselines3 import A2C

from dronesearch.agents.baselines import RandomPolicy
from dronesearch.agents.config import LearnerConfig
from dronesearch.agents.coordinator import Coordinator, NonFiniteError, ReturnNormalizer
from dronesearch.agents.factory import make_model
from dronesearch.agents.team import LearnedTeam
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.vec_env import LockstepWorld

# Small area, corner start: random drones crash often, so masked slots occur in every test.
WORLD = WorldConfig(area_width_m=12, area_height_m=12, max_steps=40, n_drones=3, n_targets=2)
NET = {"net_arch": {"pi": [16], "vf": [16]}}


def learner(**kw) -> LearnerConfig:
    base = dict(n_steps=8, learning_rate=1e-3, ent_coef=0.01, reward_scale=0.01, policy_kwargs=NET)
    base.update(kw)
    return LearnerConfig(**base)


def params(model) -> dict[str, th.Tensor]:
    return {k: v.clone() for k, v in model.policy.state_dict().items()}


def same(p, q) -> bool:
    return all(th.equal(p[k], q[k]) for k in p)


class Recorder:
    """Wraps the world's step to keep every StepResult of a rollout."""

    def __init__(self, coord: Coordinator) -> None:
        self.results = []
        world = coord.joint.world
        inner = world.step

        def step(actions):
            res = inner(actions)
            self.results.append(res)
            return res

        world.step = step


def test_models_are_independent():
    c = Coordinator(WORLD, learner(), n_worlds=4, seed=0)
    assert len(c.models) == 3 and c.names == ["drone_0", "drone_1", "drone_2"]
    assert len(set(c.model_seeds)) == 3
    start = [params(m) for m in c.models]
    for i in range(3):
        for j in range(i + 1, 3):
            assert not same(start[i], start[j])  # distinct initial parameters
    assert len({id(m.policy.optimizer) for m in c.models}) == 3
    assert len({id(m.rollout_buffer) for m in c.models}) == 3
    assert len({id(m.logger) for m in c.models}) == 3
    c.collect_rollout()
    c.update(names=["drone_1"])  # one drone's update only
    after = [params(m) for m in c.models]
    assert same(start[0], after[0]) and same(start[2], after[2])
    assert not same(start[1], after[1])
    # Each buffer holds its own drone's observations.
    rec = Recorder(c)
    c.collect_rollout()
    for i, m in enumerate(c.models):
        obs = m.rollout_buffer.observations
        assert np.array_equal(obs[1:], np.stack([r.obs[:, i] for r in rec.results[:-1]]))


def test_rewards_routed_and_crashes_masked():
    lc = learner(reward_scale=0.01)
    c = Coordinator(WORLD.model_copy(update={"max_steps": 1000}), lc, n_worlds=16, seed=1)
    rec = Recorder(c)
    before = [len(m.ep_info_buffer) for m in c.models]
    crashes = 0
    for _ in range(3):
        rec.results.clear()
        c.collect_rollout()
        r = WORLD.reward
        for i, m in enumerate(c.models):
            buf = m.rollout_buffer
            for t, res in enumerate(rec.results):
                individual = -r.step_cost * res.acted[:, i] - r.crash_penalty * res.crashed[:, i]
                expected = np.where(res.acted[:, i], 0.01 * (res.shared + individual), 0.0)
                assert np.allclose(buf.rewards[t], expected, rtol=1e-6, atol=1e-6)
                assert np.array_equal(buf.masks[t], res.acted[:, i].astype(np.float32))
                assert np.all(buf.rewards[t][~res.acted[:, i]] == 0.0)
            crashes += int(sum(res.crashed.sum() for res in rec.results))
        c.update()
    masked = sum(int((m.rollout_buffer.masks == 0).sum()) for m in c.models)
    assert crashes > 0 and masked > 0  # the test exercised crashes and masked slots
    # Episodes in the models' info buffers: one per crash or world end the drone lived to see.
    assert all(len(m.ep_info_buffer) > b for m, b in zip(c.models, before, strict=True))


def test_drone_episodes_not_logged_while_masked():
    c = Coordinator(WORLD, learner(), n_worlds=8, seed=2)
    rec = Recorder(c)
    for _ in range(8):
        c.train_iteration()
    for i, m in enumerate(c.models):
        ended = sum(
            int((res.crashed[:, i] | (res.done & res.acted[:, i])).sum()) for res in rec.results
        )
        assert len(m.ep_info_buffer) == min(ended, 100)
        assert all(ep["l"] > 0 for ep in m.ep_info_buffer)  # no zero-length masked episodes


def test_truncation_bootstraps_and_crash_does_not():
    world = WORLD.model_copy(update={"max_steps": 6, "start_margin_m": 1.5})
    lc = learner(n_steps=16, gamma=0.9)
    c = Coordinator(world, lc, n_worlds=16, seed=3)
    rec = Recorder(c)
    c.collect_rollout()
    n_trunc = n_crash = 0
    r = world.reward
    for i, m in enumerate(c.models):
        buf = m.rollout_buffer
        for t, res in enumerate(rec.results):
            individual = -r.step_cost * res.acted[:, i] - r.crash_penalty * res.crashed[:, i]
            raw = np.where(res.acted[:, i], 0.01 * (res.shared + individual), 0.0)
            trunc = res.truncated & res.acted[:, i] & ~res.crashed[:, i]
            if trunc.any():
                with th.no_grad():
                    v = m.policy.predict_values(th.as_tensor(res.final_obs[trunc, i]))
                boot = raw[trunc] + 0.9 * v.numpy().ravel()
                assert np.allclose(buf.rewards[t][trunc], boot, atol=1e-6)
                assert not np.allclose(buf.rewards[t][trunc], raw[trunc], atol=1e-6)
                n_trunc += int(trunc.sum())
            plain = ~trunc
            assert np.allclose(buf.rewards[t][plain], raw[plain], atol=1e-6)
            n_crash += int(res.crashed[:, i].sum())
    assert n_trunc > 0 and n_crash > 0


def test_single_drone_reproduces_stock_a2c_learn():
    world = WORLD.model_copy(update={"n_drones": 1, "max_steps": 20})
    lc = learner(reward_scale=1.0)
    c = Coordinator(world, lc, n_worlds=1, seed=5)
    for _ in range(6):
        c.train_iteration()
    joint = LockstepWorld(BatchedSearchWorld(world, 1, seed=c.world_seed))
    stock = make_model(lc, joint.views[0], c.model_seeds[0], masked=False)
    stock.learn(6 * lc.n_steps)
    assert same(params(c.models[0]), params(stock))
    assert c.models[0].num_timesteps == stock.num_timesteps == 6 * lc.n_steps
    assert c.models[0]._n_updates == stock._n_updates
    assert list(c.models[0].ep_info_buffer) == list(stock.ep_info_buffer)


def same_episodes(a, b) -> bool:
    return repr(a) == repr(b)  # NaN-aware (area_covered is NaN without coverage tracking)


def run(c: Coordinator, k: int):
    eps = []
    for _ in range(k):
        eps += c.train_iteration().episodes
    return eps


def test_same_seed_same_run_other_seed_other_run():
    np.random.seed(123)
    th.manual_seed(123)
    outside = (np.random.get_state()[1].copy(), th.get_rng_state().clone())
    # Interleaved on purpose: each coordinator keeps its own generator states.
    a, b = (Coordinator(WORLD, learner(), n_worlds=4, seed=7) for _ in range(2))
    ea, eb = run(a, 4), run(b, 4)
    assert np.array_equal(np.random.get_state()[1], outside[0])  # global generators untouched
    assert th.equal(th.get_rng_state(), outside[1])
    assert same_episodes(ea, eb) and len(ea) > 0
    assert all(same(params(x), params(y)) for x, y in zip(a.models, b.models, strict=True))
    c = Coordinator(WORLD, learner(), n_worlds=4, seed=8)
    run(c, 4)
    assert not same(params(a.models[0]), params(c.models[0]))


@pytest.mark.parametrize(
    "kw",
    [
        {},
        {"batched_team": False},
        {"algo": "PPO", "n_epochs": 2, "batch_size": 16},
        {"normalize_reward": True},
        {"optimizer": "adam"},  # Adam's moments travel in the SB3 zip
        {"optimizer": "sgd", "loss_reduction": "sum", "max_grad_norm": None, "learning_rate": 1e-5},
    ],
    ids=["a2c", "a2c-per-model", "ppo", "normalize", "adam", "sgd-sum-noclip"],
)
def test_resume_is_exact(kw):
    lc = learner(**kw)
    full = Coordinator(WORLD, lc, n_worlds=4, seed=11)
    assert (full.batched is not None) == (lc.algo == "A2C" and lc.batched_team)
    run(full, 3)
    state = pickle.loads(pickle.dumps(full.state_dict()))
    tail_full = run(full, 4)
    resumed = Coordinator(WORLD, lc, n_worlds=4, seed=11)
    resumed.load_state_dict(state)
    tail_resumed = run(resumed, 4)
    assert same_episodes(tail_full, tail_resumed) and len(tail_full) > 0
    for x, y in zip(full.models, resumed.models, strict=True):
        assert same(params(x), params(y))
        assert x.num_timesteps == y.num_timesteps and x._n_updates == y._n_updates
        assert list(x.ep_info_buffer) == list(y.ep_info_buffer)
    assert full.ticks == resumed.ticks and full.world_steps == resumed.world_steps
    other = Coordinator(WORLD, lc, n_worlds=2, seed=11)
    with pytest.raises(ValueError, match="n_worlds"):
        other.load_state_dict(state)


def test_resume_accepts_a_state_saved_before_the_newer_learner_keys():
    """A key added to LearnerConfig since a checkpoint, with its default, is no change."""
    lc = learner()
    full = Coordinator(WORLD, lc, n_worlds=4, seed=11)
    run(full, 1)
    state = pickle.loads(pickle.dumps(full.state_dict()))
    for key in ("optimizer", "adam_eps", "loss_reduction"):
        del state["identity"]["learner"][key]
    Coordinator(WORLD, lc, n_worlds=4, seed=11).load_state_dict(state)
    state["identity"]["learner"]["loss_reduction"] = "sum"
    with pytest.raises(ValueError, match="learner"):
        Coordinator(WORLD, lc, n_worlds=4, seed=11).load_state_dict(state)


def test_resume_is_exact_with_a_random_teammate():
    world, lc = WORLD, learner()
    make = lambda: Coordinator(  # noqa: E731
        world, lc, n_worlds=4, seed=14, teammates={2: RandomPolicy(world, seed=3, drone=2)}
    )
    full = make()
    run(full, 2)
    state = pickle.loads(pickle.dumps(full.state_dict()))
    tail_full = run(full, 3)
    resumed = make()
    resumed.load_state_dict(state)  # the teammate's generator state comes back too
    assert same_episodes(tail_full, run(resumed, 3))


def test_ppo_trains():
    c = Coordinator(WORLD, learner(algo="PPO", n_epochs=2, batch_size=16), n_worlds=4, seed=4)
    start = [params(m) for m in c.models]
    res = c.train_iteration()
    assert res.losses and all(np.isfinite(v) for v in res.losses.values())
    assert "drone_0/train/value_loss" in res.losses
    assert all(not same(s, params(m)) for s, m in zip(start, c.models, strict=True))


def test_shared_mode(tmp_path):
    c = Coordinator(WORLD, learner(sharing="shared"), n_worlds=4, seed=6)
    assert len(c.models) == 1 and c.names == ["shared"]
    m = c.models[0]
    assert m.n_envs == 12
    rec = Recorder(c)
    start = params(m)
    c.collect_rollout()
    obs = m.rollout_buffer.observations  # (steps, B x N, D), slot k * B + b
    for t, res in enumerate(rec.results[:-1]):
        for k in range(3):
            assert np.array_equal(obs[t + 1, k * 4 : (k + 1) * 4], res.obs[:, k])
            assert np.array_equal(m.rollout_buffer.masks[t, k * 4 : (k + 1) * 4], res.acted[:, k])
    c.update()
    assert not same(start, params(m))
    paths = c.save_models(tmp_path)
    assert [p.name for p in paths] == ["shared.zip"]
    team = LearnedTeam.load(tmp_path, n_drones=3)
    assert team.n_drones == 3


def test_save_models_and_team(tmp_path):
    c = Coordinator(WORLD, learner(), n_worlds=2, seed=9)
    c.train_iteration()
    paths = c.save_models(tmp_path)
    assert [p.name for p in paths] == ["drone_0.zip", "drone_1.zip", "drone_2.zip"]
    for p, m in zip(paths, c.models, strict=True):
        assert same(params(A2C.load(p, device="cpu")), params(m))
    obs = c.joint.obs
    acts = c.team().act(obs, np.zeros(2, dtype=bool), deterministic=True)
    loaded = LearnedTeam.load(tmp_path, n_drones=3).act(obs, np.zeros(2, dtype=bool))
    assert np.array_equal(acts, loaded)


def test_fixed_teammate():
    hover = lambda obs, start: np.full(len(obs), 4)  # noqa: E731 - turn in place forever
    c = Coordinator(WORLD, learner(), n_worlds=4, seed=10, teammates={1: hover})
    assert c.names == ["drone_0", "drone_2"]
    rec = Recorder(c)
    c.train_iteration()
    assert all(not r.crashed[:, 1].any() for r in rec.results)
    acts = c.team().act(c.joint.obs, np.zeros(4, dtype=bool))
    assert np.all(acts[:, 1] == 4)


def test_nonfinite_observation_and_loss():
    c = Coordinator(WORLD, learner(), n_worlds=2, seed=12)
    c.joint.world.pos[1, 2, 0] = np.nan
    with pytest.raises(NonFiniteError, match="observation at world 1, drone_2"):
        c.train_iteration()
    c = Coordinator(WORLD, learner(), n_worlds=2, seed=12)
    with th.no_grad():
        next(c.models[1].policy.value_net.parameters()).fill_(np.inf)
    with pytest.raises(NonFiniteError, match="drone_1"):
        c.train_iteration()


def test_return_normalizer_ignores_masked_slots():
    a, b = ReturnNormalizer(3, 0.9), ReturnNormalizer(3, 0.9)
    rng = np.random.default_rng(0)
    mask = np.array([True, True, False])
    for _ in range(20):
        r = rng.normal(0, 5, 3)
        r2 = r.copy()
        r2[2] = 1e6  # a masked slot's value must not matter
        out_a = a(r, np.zeros(3, bool), mask)
        out_b = b(r2, np.zeros(3, bool), mask)
        assert np.array_equal(out_a[:2], out_b[:2])
    assert a.rms.count == pytest.approx(40 + 1e-4)


def test_tensorboard_prefixes(tmp_path):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    c = Coordinator(
        WORLD, learner(), n_worlds=2, seed=13, tensorboard_dir=str(tmp_path), log_interval=1
    )
    run(c, 3)
    c.close()
    tags = EventAccumulator(str(tmp_path)).Reload().Tags()["scalars"]
    for i in range(3):
        assert f"drone_{i}/train/value_loss" in tags
        assert f"drone_{i}/time/fps" in tags
    assert all(t.split("/")[0] in {"drone_0", "drone_1", "drone_2"} for t in tags)


@pytest.mark.parametrize(
    ("sharing", "ent_final"), [("independent", 0.0), ("shared", 0.0), ("independent", -0.01)]
)
def test_linear_schedules_reach_their_final_values(sharing, ent_final):
    """Learning rate (SB3's own schedule) and entropy weight (set by the coordinator) decay
    linearly over the step budget, the entropy weight past 0 into a penalty if asked; with no
    schedule they stay constant."""
    total = 4 * 8 * 10  # ten updates of 4 worlds x 8 steps
    lrn = learner(
        sharing=sharing,
        learning_rate_schedule="linear",
        learning_rate_final_fraction=0.1,
        ent_coef=0.02,
        ent_coef_final=ent_final,
    )
    coord = Coordinator(WORLD, lrn, n_worlds=4, seed=0, total_world_steps=total)
    rates, ents = [], []
    for _ in range(10):
        coord.train_iteration()
        model = coord._learners[0].model
        rates.append(model.policy.optimizer.param_groups[0]["lr"])
        ents.append(model.ent_coef)
    assert rates == sorted(rates, reverse=True) and ents == sorted(ents, reverse=True)
    assert rates[0] < 1e-3 and rates[-1] == pytest.approx(1e-4, rel=1e-6)
    assert ents[-1] == pytest.approx(ent_final, abs=1e-12) and ents[0] < 0.02

    flat = Coordinator(WORLD, learner(), n_worlds=4, seed=0, total_world_steps=total)
    flat.train_iteration()
    model = flat._learners[0].model
    assert model.policy.optimizer.param_groups[0]["lr"] == 1e-3 and model.ent_coef == 0.01


def test_learning_rate_warmup_ramps_in_then_follows_the_schedule(tmp_path):
    """The rate rises linearly over the warm-up share of the budget, then decays as without
    it; a saved model loads with its schedule (SB3 pickles it)."""
    total = 4 * 8 * 10  # ten updates of 4 worlds x 8 steps
    common = {"learning_rate_schedule": "linear", "learning_rate_final_fraction": 0.1}
    rates = {}
    for warm in (0.0, 0.45):
        lrn = learner(learning_rate_warmup_fraction=warm, **common)
        coord = Coordinator(WORLD, lrn, n_worlds=4, seed=0, total_world_steps=total)
        rates[warm] = []
        for _ in range(10):
            coord.train_iteration()
            rates[warm].append(coord._learners[0].model.policy.optimizer.param_groups[0]["lr"])
    plain, warm = rates[0.0], rates[0.45]
    # progress done after update k is (k + 1) / 10: ramp factors 0.1/0.45 .. 0.4/0.45, then 1
    for k in range(4):
        assert warm[k] == pytest.approx(plain[k] * (k + 1) / 10 / 0.45, rel=1e-9)
    assert warm[:4] == sorted(warm[:4]) and warm[4:] == pytest.approx(plain[4:], rel=1e-12)
    coord.save_models(tmp_path)
    loaded = A2C.load(tmp_path / "drone_0.zip", device="cpu")
    assert loaded.lr_schedule(0.9) == pytest.approx(coord.models[0].lr_schedule(0.9))
