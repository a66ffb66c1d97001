"""The batched team (agents.batched) against the per-model path it replaces.

Two coordinators with the same seed, one with ``batched_team`` on and one off, must make the
same rollouts (actions, values, log-probabilities, masks) and, after every update, hold the
same parameters and optimizer states, bit for bit, with crashed (masked) slots present.
"""

from __future__ import annotations

import io
import zipfile

import numpy as np
import pytest
import torch as th
from stable_baselines3 import A2C

from dronesearch.agents.batched import BatchedTeam, why_not_batchable
from dronesearch.agents.config import LearnerConfig
from dronesearch.agents.coordinator import Coordinator, NonFiniteError
from dronesearch.envs.config import WorldConfig

# Small area, corner start: random drones crash often, so masked slots occur in every run.
NET = {"net_arch": {"pi": [64, 32], "vf": [64, 32]}}


def world(n_drones: int) -> WorldConfig:
    return WorldConfig(
        area_width_m=12, area_height_m=12, max_steps=40, n_drones=n_drones, n_targets=2
    )


def learner(**kw) -> LearnerConfig:
    base = dict(n_steps=8, learning_rate=1e-3, ent_coef=0.01, reward_scale=0.01, policy_kwargs=NET)
    base.update(kw)
    return LearnerConfig(**base)


def pair(n_drones: int, n_worlds: int = 8, seed: int = 3, **kw) -> tuple[Coordinator, Coordinator]:
    """(batched, per-model) coordinators that should run the same."""
    a = Coordinator(world(n_drones), learner(batched_team=True, **kw), n_worlds, seed=seed)
    b = Coordinator(world(n_drones), learner(batched_team=False, **kw), n_worlds, seed=seed)
    assert a.batched is not None and b.batched is None
    return a, b


def assert_same_models(a: Coordinator, b: Coordinator) -> None:
    for x, y in zip(a.models, b.models, strict=True):
        px, py = x.policy.state_dict(), y.policy.state_dict()
        assert px.keys() == py.keys()
        for k in px:
            assert th.equal(px[k], py[k]), k
        ox, oy = x.policy.optimizer.state_dict()["state"], y.policy.optimizer.state_dict()["state"]
        assert ox.keys() == oy.keys()
        for i in ox:
            for key in ox[i]:
                assert th.equal(th.as_tensor(ox[i][key]), th.as_tensor(oy[i][key]))
        assert x._n_updates == y._n_updates and x.num_timesteps == y.num_timesteps


@pytest.mark.parametrize(
    ("n_drones", "kw"),
    [
        (3, {}),
        (5, {}),
        (3, {"normalize_advantage": True, "gae_lambda": 0.95, "max_grad_norm": 0.1}),
        (5, {"loss_reduction": "sum", "max_grad_norm": None, "learning_rate": 1e-5}),
        (3, {"optimizer": "adam", "policy_kwargs": {"net_arch": {"pi": [8], "vf": [8]}}}),
    ],
    ids=["3", "5", "3-normadv-gae-clip", "5-sum-noclip", "3-adam-tiny"],
)
def test_batched_equals_per_model(n_drones, kw):
    a, b = pair(n_drones, **kw)
    masked = 0
    for _ in range(5):
        ea, eb = a.train_iteration(), b.train_iteration()
        for x, y in zip(a.models, b.models, strict=True):
            bx, by = x.rollout_buffer, y.rollout_buffer
            for field in ("actions", "values", "log_probs", "masks", "returns", "advantages"):
                assert np.array_equal(getattr(bx, field), getattr(by, field)), field
            masked += int((bx.masks == 0).sum())
        assert repr(ea.episodes) == repr(eb.episodes)  # NaN-aware
        assert ea.losses == eb.losses and ea.losses
        assert_same_models(a, b)
    assert masked > 0  # crashed drones' slots were in the batch
    assert repr(a._rng) == repr(b._rng)  # the runs consumed the same random numbers


def test_both_layer_kinds_are_exercised():
    """At 8 worlds the hidden layers run as one baddbmm, the value head per model."""
    a, _ = pair(3)
    assert a.batched is not None
    assert a.batched.bmm["mlp_extractor.policy_net.0.weight"]
    assert not a.batched.bmm["value_net.weight"]
    tiny, _ = pair(3, n_worlds=1, policy_kwargs={"net_arch": {"pi": [8], "vf": [8]}})
    # Which of its one-row layers match depends on the CPU's kernels (none with AVX-512, the
    # value head with AVX2); most run per model on either.
    assert tiny.batched is not None and not all(tiny.batched.bmm.values())
    run_both = pair(3, n_worlds=1, policy_kwargs={"net_arch": {"pi": [8], "vf": [8]}})
    for _ in range(3):
        run_both[0].train_iteration()
        run_both[1].train_iteration()
    assert_same_models(*run_both)


def test_parameters_are_views_that_the_optimizers_update():
    a, _ = pair(3)
    team = a.batched
    assert team is not None
    for k, m in enumerate(a.models):
        for name, p in m.policy.named_parameters():
            assert p.data_ptr() == team.stacked[name][k].data_ptr()
    a.train_iteration()  # the optimizers step the models' own parameters in place
    for k, m in enumerate(a.models):
        for name, p in m.policy.named_parameters():
            assert th.equal(p, team.stacked[name][k])


def test_masked_slots_carry_zero_gradient():
    """Garbage in the masked slots (observations, actions, advantages) changes nothing."""
    a, b = (Coordinator(world(3), learner(), 8, seed=5) for _ in range(2))
    for c in (a, b):
        c.collect_rollout()
    rng = np.random.default_rng(0)
    masked = 0
    for m in b.models:
        buf = m.rollout_buffer
        off = buf.masks == 0
        masked += int(off.sum())
        buf.observations[off] = rng.normal(0, 100, buf.observations[off].shape)
        buf.actions[off] = (buf.actions[off] + 1) % 5
    assert masked > 0
    a.update()
    b.update()
    assert_same_models(a, b)


def test_a_fully_masked_model_makes_no_update():
    a, b = pair(3)
    for c in (a, b):
        c.collect_rollout()
        c.models[1].rollout_buffer.masks[:] = 0.0
    before = {k: v.clone() for k, v in a.models[1].policy.state_dict().items()}
    a.update()
    b.update()
    assert_same_models(a, b)
    after = a.models[1].policy.state_dict()
    assert all(th.equal(before[k], after[k]) for k in before)
    assert not a.models[1].policy.optimizer.state  # RMSprop never stepped


def test_saved_zips_hold_one_model_and_load_with_stock_a2c(tmp_path):
    a, b = pair(3)
    a.train_iteration()
    b.train_iteration()
    paths = a.save_models(tmp_path / "a")
    ref = b.save_models(tmp_path / "b")
    for pa, pb, m in zip(paths, ref, a.models, strict=True):
        with zipfile.ZipFile(pa) as za, zipfile.ZipFile(pb) as zb:
            sizes_a = {i.filename: i.file_size for i in za.infolist()}
            sizes_b = {i.filename: i.file_size for i in zb.infolist()}
        # the stacked storage of all drones is not saved with each one
        assert sizes_a["policy.pth"] <= sizes_b["policy.pth"] + 1024
        loaded = A2C.load(pa, device="cpu")
        for k, v in loaded.policy.state_dict().items():
            assert th.equal(v, m.policy.state_dict()[k])
    blob = io.BytesIO()
    a.models[0].save(blob)
    assert len(blob.getvalue()) < 1.2 * len(pa.read_bytes())


def test_diverged_parameters_name_the_drone_as_the_per_model_path_does():
    messages = []
    for c in pair(3):
        with th.no_grad():
            c.models[2].policy.action_net.bias.fill_(1e7)
        with pytest.raises(NonFiniteError) as info:
            c.train_iteration()
        messages.append(str(info.value))
    assert messages[0] == messages[1]
    assert "drone_2" in messages[0] and "action_net.bias" in messages[0]


def test_per_model_path_for_ppo_shared_and_off():
    w = world(3)
    assert Coordinator(w, learner(), 2, seed=0).batched is not None  # the default
    for kw in (
        {"algo": "PPO", "n_epochs": 1, "batch_size": 16},
        {"sharing": "shared"},
        {"batched_team": False},
    ):
        assert Coordinator(w, learner(**kw), 2, seed=0).batched is None
    ppo = Coordinator(w, learner(algo="PPO", n_epochs=1, batch_size=16), 2, seed=0)
    assert "masked A2C" in str(why_not_batchable(ppo.models))
    with pytest.raises(ValueError, match="cannot be batched"):
        BatchedTeam(ppo.models)


def test_config_key_is_a_strict_bool():
    assert LearnerConfig().batched_team is True
    with pytest.raises(ValueError, match="batched_team"):
        LearnerConfig(batched_team="sometimes")
