"""Masked A2C/PPO: equal to stock SB3 with nothing masked, zero gradient from masked slots."""

from __future__ import annotations

import io

import numpy as np
import pytest
import torch as th
from stable_baselines3 import A2C, PPO
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.save_util import load_from_zip_file

from dronesearch.agents.config import LearnerConfig
from dronesearch.agents.factory import make_model, policy_kwargs
from dronesearch.agents.masked import MaskedA2C, MaskedRolloutBuffer, NonFiniteError
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.vec_env import LockstepWorld

WORLD = WorldConfig(area_width_m=15, area_height_m=15, max_steps=30, n_drones=1, n_targets=1)
N_STEPS = 6


def learner(algo="A2C", **kw) -> LearnerConfig:
    base = dict(
        algo=algo,
        n_steps=N_STEPS,
        learning_rate=1e-3,
        ent_coef=0.01,
        policy_kwargs={"net_arch": {"pi": [16], "vf": [16]}},
    )
    if algo == "PPO":
        base.update(n_epochs=2, batch_size=6)
    base.update(kw)
    return LearnerConfig(**base)


def model(lc: LearnerConfig, n_envs: int, masked: bool = True, seed: int = 3):
    joint = LockstepWorld(BatchedSearchWorld(WORLD, n_envs, seed=0))
    m = make_model(lc, joint.views[0], seed, masked=masked)
    m.set_logger(Logger(None, []))
    return m


def rollout_data(n_envs: int, seed: int = 0) -> dict[str, np.ndarray]:
    """Random but well-formed rollout arrays (steps, envs, ...)."""
    rng = np.random.default_rng(seed)
    return dict(
        obs=rng.uniform(0, 1, (N_STEPS, n_envs, WORLD_OBS_DIM)).astype(np.float32),
        actions=rng.integers(0, 6, (N_STEPS, n_envs)),
        rewards=rng.normal(0, 1, (N_STEPS, n_envs)).astype(np.float32),
        starts=(rng.random((N_STEPS, n_envs)) < 0.2).astype(np.float32),
        values=rng.normal(0, 1, (N_STEPS, n_envs)).astype(np.float32),
        log_probs=rng.normal(-1.8, 0.1, (N_STEPS, n_envs)).astype(np.float32),
        last_values=rng.normal(0, 1, n_envs).astype(np.float32),
        last_dones=rng.random(n_envs) < 0.3,
    )


WORLD_OBS_DIM = BatchedSearchWorld(WORLD, 1, seed=0).obs_dim


def fill(m, data, mask=None) -> None:
    buf = m.rollout_buffer
    buf.reset()
    for t in range(N_STEPS):
        kw = {} if mask is None else {"mask": mask[t]}
        buf.add(
            data["obs"][t],
            data["actions"][t].reshape(-1, 1),
            data["rewards"][t],
            data["starts"][t],
            th.as_tensor(data["values"][t]),
            th.as_tensor(data["log_probs"][t]),
            **kw,
        )
    buf.compute_returns_and_advantage(th.as_tensor(data["last_values"]), data["last_dones"])


def train(m, data, mask=None, np_seed: int = 0) -> dict[str, th.Tensor]:
    fill(m, data, mask)
    np.random.seed(np_seed)  # the minibatch permutation
    m.train()
    return {k: v.clone() for k, v in m.policy.state_dict().items()}


def assert_same(p, q, exact: bool = False) -> None:
    for k in p:
        if exact:
            assert th.equal(p[k], q[k]), k
        else:
            assert th.allclose(p[k], q[k], rtol=1e-5, atol=1e-6), k


def assert_differ(p, q) -> None:
    assert any(not th.allclose(p[k], q[k], rtol=1e-5, atol=1e-6) for k in p)


@pytest.mark.parametrize(
    "algo,kw",
    [
        ("A2C", {}),
        ("A2C", {"normalize_advantage": True}),
        ("PPO", {}),
        ("PPO", {"normalize_advantage": True}),
    ],
)
def test_equals_stock_when_nothing_masked(algo, kw):
    lc = learner(algo, **kw)
    data = rollout_data(4)
    before = {k: v.clone() for k, v in model(lc, 4, masked=False).policy.state_dict().items()}
    stock = train(model(lc, 4, masked=False), data)
    masked = train(model(lc, 4, masked=True), data)
    assert_differ(before, stock)  # the update did something
    assert_same(stock, masked)


def test_masked_a2c_equals_stock_on_the_unmasked_worlds():
    """Masking world 3 everywhere = stock A2C on worlds 0-2 only (mask-sum normalisation)."""
    lc = learner("A2C", normalize_advantage=True)
    data = rollout_data(4)
    mask = np.ones((N_STEPS, 4), dtype=np.float32)
    mask[:, 3] = 0.0
    masked = train(model(lc, 4), data, mask)
    sub = {k: (v[:3] if k.startswith("last") else v[:, :3]) for k, v in data.items()}
    stock = train(model(lc, 3, masked=False), sub)
    assert_same(stock, masked)


@pytest.mark.parametrize("algo", ["A2C", "PPO"])
def test_masked_slots_carry_zero_gradient(algo):
    lc = learner(algo, normalize_advantage=True)
    data = rollout_data(4, seed=1)
    rng = np.random.default_rng(7)
    # Masks as the drone views make them: a masked run follows the drone's crash (a done, so
    # the next slot starts an episode) and ends with its world's reset (a done too).
    mask = np.ones((N_STEPS, 4), dtype=np.float32)
    mask[2:4, 1] = 0.0
    mask[0:2, 2] = 0.0
    mask[3:, 3] = 0.0
    data["starts"][:] = 0.0
    data["starts"][[2, 4], 1] = 1.0
    data["starts"][2, 2] = 1.0
    data["starts"][3, 3] = 1.0
    # Perturb only masked slots (their obs, actions, rewards and hence returns/advantages).
    off = mask == 0
    bent = {k: v.copy() for k, v in data.items()}
    bent["obs"][off] = rng.uniform(-5, 5, bent["obs"][off].shape)
    bent["actions"][off] = (bent["actions"][off] + 3) % 6
    bent["rewards"][off] += 100.0
    bent["values"][off] -= 50.0
    base = train(model(lc, 4), data, mask)
    assert_same(base, train(model(lc, 4), bent, mask), exact=True)

    # Gradients directly: the loss gradient w.r.t. masked observations is exactly zero.
    m = model(lc, 4)
    fill(m, data, mask)
    batch = next(m.rollout_buffer.get(batch_size=None))
    obs = batch.observations.clone().requires_grad_(True)
    values, log_prob, entropy = m.policy.evaluate_actions(obs, batch.actions.long().flatten())
    total = batch.masks.sum()
    adv = batch.advantages
    loss = (
        -(adv * log_prob * batch.masks).sum()
        + ((batch.returns - values.flatten()) ** 2 * batch.masks).sum()
        - (entropy * batch.masks).sum()
    ) / total
    loss.backward()
    grad_norm = obs.grad.abs().sum(dim=1)
    assert th.all(grad_norm[batch.masks == 0] == 0)
    assert th.all(grad_norm[batch.masks == 1] > 0)

    # And the test can fail: perturbing one unmasked slot does change the update.
    bent2 = {k: v.copy() for k, v in data.items()}
    bent2["rewards"][0, 0] += 100.0
    assert_differ(base, train(model(lc, 4), bent2, mask))


def test_fully_masked_rollout_makes_no_update():
    lc = learner("A2C")
    m = model(lc, 2)
    before = {k: v.clone() for k, v in m.policy.state_dict().items()}
    after = train(m, rollout_data(2), np.zeros((N_STEPS, 2), dtype=np.float32))
    assert_same(before, after, exact=True)


def test_nonfinite_loss_raises_before_update():
    lc = learner("A2C")
    m = model(lc, 2)
    data = rollout_data(2)
    data["rewards"][2, 1] = np.nan
    before = {k: v.clone() for k, v in m.policy.state_dict().items()}
    with pytest.raises(NonFiniteError, match="non-finite loss"):
        train(m, data)
    assert_same(before, {k: v for k, v in m.policy.state_dict().items()}, exact=True)


@pytest.mark.parametrize("algo,plain", [("A2C", A2C), ("PPO", PPO)])
def test_saved_zip_loads_with_stock_class(algo, plain):
    m = model(learner(algo), 2)
    assert isinstance(m.rollout_buffer, MaskedRolloutBuffer)
    buf = io.BytesIO()
    m.save(buf)
    buf.seek(0)
    data, _, _ = load_from_zip_file(buf)
    assert "rollout_buffer_class" not in data  # nothing in the zip points at agents.masked
    buf.seek(0)
    loaded = plain.load(buf, device="cpu")
    assert type(loaded) is plain and type(loaded.rollout_buffer) is not MaskedRolloutBuffer
    obs = np.random.default_rng(0).uniform(0, 1, (5, WORLD_OBS_DIM)).astype(np.float32)
    a1, _ = m.predict(obs, deterministic=True)
    a2, _ = loaded.predict(obs, deterministic=True)
    assert np.array_equal(a1, a2)
    # ... and the masked class reloads with its masked buffer.
    buf.seek(0)
    again = MaskedA2C.load(buf, device="cpu") if algo == "A2C" else None
    if again is not None:
        assert isinstance(again.rollout_buffer, MaskedRolloutBuffer)


# ------------------------------------------------------------ learner options the paper leaves
def grads_after_one_update(lc: LearnerConfig, data, mask=None) -> dict[str, th.Tensor]:
    """The gradient of one update's loss (SB3 leaves it in ``.grad`` after the step)."""
    m = model(lc, 4)
    fill(m, data, mask)
    m.train()
    return {k: p.grad.clone() for k, p in m.policy.named_parameters()}


@pytest.mark.parametrize("max_grad_norm", [1e9, None], ids=["huge", "off"])
@pytest.mark.parametrize("masked", [False, True], ids=["all", "with-mask"])
def test_sum_reduction_is_n_times_the_mean_gradient(max_grad_norm, masked):
    data = rollout_data(4, seed=2)
    mask = None
    n = N_STEPS * 4
    if masked:
        mask = np.ones((N_STEPS, 4), dtype=np.float32)
        mask[3:, 1] = 0.0
        n = int(mask.sum())
    mean = grads_after_one_update(learner(max_grad_norm=max_grad_norm), data, mask)
    summed = grads_after_one_update(
        learner(max_grad_norm=max_grad_norm, loss_reduction="sum"), data, mask
    )
    for k in mean:
        assert th.allclose(summed[k], n * mean[k], rtol=1e-4, atol=1e-6), k
    assert any(float(g.abs().max()) > 0 for g in mean.values())


def test_sum_reduction_logs_the_mean_losses():
    data = rollout_data(4, seed=2)
    logs = []
    for reduction in ("mean", "sum"):
        m = model(learner(loss_reduction=reduction), 4)
        fill(m, data)
        m.train()
        logs.append({k: v for k, v in m.logger.name_to_value.items() if "loss" in k})
    assert logs[0] == logs[1] and logs[0]


def test_no_clipping_equals_stock_with_an_infinite_norm():
    """``max_grad_norm: null`` is SB3's ``inf``: stock SB3's clip is then a no-op."""
    data = rollout_data(4, seed=3)
    off = learner(max_grad_norm=None)
    assert off.sb3_kwargs()["max_grad_norm"] == float("inf")
    stock = train(model(off, 4, masked=False), data)  # SB3's clip_grad_norm_ with inf
    masked = train(model(off, 4), data)  # the masked update skips the clip
    assert_same(stock, masked, exact=True)
    clipped = train(model(learner(max_grad_norm=0.5), 4), data)
    assert_differ(clipped, masked)  # the clip was active in this rollout: the test can fail
    with pytest.raises(ValueError, match="greater than 0"):
        learner(max_grad_norm=0.0)


@pytest.mark.parametrize(
    ("kw", "cls"),
    [
        ({}, th.optim.RMSprop),
        ({"optimizer": "rmsprop"}, th.optim.RMSprop),
        ({"use_rms_prop": False}, th.optim.Adam),
        ({"optimizer": "adam"}, th.optim.Adam),
        ({"optimizer": "adam", "adam_eps": 1e-8}, th.optim.Adam),
        ({"optimizer": "sgd"}, th.optim.SGD),
    ],
)
def test_optimizer_choice_reaches_sb3(kw, cls):
    lc = learner(**kw)
    opt = model(lc, 2).policy.optimizer
    assert type(opt) is cls
    group = opt.param_groups[0]
    assert group["lr"] == lc.learning_rate
    if cls is th.optim.RMSprop:
        assert (group["alpha"], group["eps"]) == (0.99, lc.rms_prop_eps)
    elif cls is th.optim.Adam:
        assert group["eps"] == lc.adam_eps
    else:
        assert group["momentum"] == 0


def test_adam_is_what_use_rms_prop_false_always_was():
    """``optimizer: adam`` = ``use_rms_prop: false`` = stock A2C(use_rms_prop=False), exactly."""
    data = rollout_data(4, seed=4)
    joint = LockstepWorld(BatchedSearchWorld(WORLD, 4, seed=0))
    legacy = learner(use_rms_prop=False)
    old = A2C(
        "MlpPolicy",
        joint.views[0],
        policy_kwargs=policy_kwargs(learner()),  # no optimizer entries: SB3's own Adam
        seed=3,
        device="cpu",
        **legacy.sb3_kwargs(),
    )
    old.set_logger(Logger(None, []))
    expected = train(old, data)
    assert_same(expected, train(model(legacy, 4), data), exact=True)
    assert_same(expected, train(model(learner(optimizer="adam"), 4), data), exact=True)
    assert_differ(expected, train(model(learner(optimizer="sgd"), 4), data))


@pytest.mark.parametrize("optimizer", ["adam", "sgd"])
def test_other_optimizers_save_and_load_with_their_state(optimizer):
    lc = learner(optimizer=optimizer, loss_reduction="sum", max_grad_norm=None)
    m = model(lc, 4)
    train(m, rollout_data(4))
    buf = io.BytesIO()
    m.save(buf)
    for cls in (A2C, MaskedA2C):
        buf.seek(0)
        loaded = cls.load(buf, device="cpu")
        assert type(loaded.policy.optimizer) is type(m.policy.optimizer)
        assert loaded.max_grad_norm == float("inf")
        saved, got = m.policy.optimizer.state_dict(), loaded.policy.optimizer.state_dict()
        assert saved["param_groups"] == got["param_groups"]
        for k, v in saved["state"].items():
            for name, x in v.items():
                assert th.equal(th.as_tensor(x), th.as_tensor(got["state"][k][name])), name
    assert loaded.loss_reduction == "sum"  # the masked class reads its option back
    obs = np.random.default_rng(0).uniform(0, 1, (5, WORLD_OBS_DIM)).astype(np.float32)
    a1, a2 = (x.predict(obs, deterministic=True)[0] for x in (m, loaded))
    assert np.array_equal(a1, a2)


def test_stock_class_refuses_sum_reduction():
    with pytest.raises(ValueError, match="loss_reduction"):
        model(learner(loss_reduction="sum"), 2, masked=False)
