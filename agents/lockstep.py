"""Pieces of ``agents.coordinator`` that are not the loop itself.

A running-return reward normaliser that skips masked slots, a TensorBoard writer prefixing
each model's keys, generator-state helpers, the per-step NaN/inf check, and the check that
an update left a model able to act.
"""

from __future__ import annotations

import contextlib
import random
from collections.abc import Iterator
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.logger import KVWriter
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.utils import obs_as_tensor

from dronesearch.agents.masked import NonFiniteError
from dronesearch.envs.core import EPISODE_KEYS, StepResult
from dronesearch.envs.draws import ALL_DRAW_KEYS


class ReturnNormalizer:
    """Training reward / running std of the discounted return, per SB3's ``VecNormalize``.

    Only slots whose drone acted enter the statistics.
    """

    def __init__(self, n_slots: int, gamma: float, clip: float = 10.0, epsilon: float = 1e-8):
        self.rms = RunningMeanStd(shape=())
        self.returns = np.zeros(n_slots)
        self.gamma, self.clip, self.epsilon = gamma, clip, epsilon

    def __call__(self, rewards: np.ndarray, dones: np.ndarray, mask: np.ndarray) -> np.ndarray:
        """Normalised rewards (float32); updates the statistics from unmasked slots."""
        self.returns = self.returns * self.gamma + rewards
        if mask.any():
            self.rms.update(self.returns[mask])
        out = np.clip(rewards / np.sqrt(self.rms.var + self.epsilon), -self.clip, self.clip)
        self.returns[dones] = 0.0
        return out.astype(np.float32)

    def state_dict(self) -> dict[str, Any]:
        """Statistics and running returns."""
        r = self.rms
        return {"mean": r.mean, "var": r.var, "count": r.count, "returns": self.returns.copy()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore ``state_dict``."""
        self.rms.mean, self.rms.var, self.rms.count = state["mean"], state["var"], state["count"]
        self.returns = state["returns"].copy()


class PrefixedWriter(KVWriter):
    """Writes a model's scalars into a shared writer under ``prefix`` (``drone_0/``)."""

    def __init__(self, inner: KVWriter, prefix: str) -> None:
        self.inner, self.prefix = inner, prefix

    def write(
        self, key_values: dict[str, Any], key_excluded: dict[str, tuple[str, ...]], step: int = 0
    ) -> None:
        """Write the scalars with the prefix added to every key."""
        p = self.prefix
        self.inner.write(
            {p + k: v for k, v in key_values.items()},
            {p + k: v for k, v in key_excluded.items()},
            step,
        )

    def close(self) -> None:
        """The shared writer is closed by the coordinator."""


@contextlib.contextmanager
def no_distribution_validation() -> Iterator[None]:
    """Skip torch's argument checks on distributions (about 60 us per policy call here).

    Observations and losses are checked for NaN/inf by the coordinator instead.
    """
    previous = th.distributions.Distribution._validate_args
    th.distributions.Distribution.set_default_validate_args(False)
    try:
        yield
    finally:
        th.distributions.Distribution.set_default_validate_args(previous)


def global_rng_state() -> dict[str, Any]:
    """The states of numpy's, torch's and python's global generators."""
    return {
        "numpy": np.random.get_state(),
        "torch": th.get_rng_state(),
        "python": random.getstate(),
    }


def set_global_rng_state(state: dict[str, Any]) -> None:
    """Restore ``global_rng_state()``."""
    np.random.set_state(state["numpy"])
    th.set_rng_state(state["torch"])
    random.setstate(state["python"])


def check_step(res: StepResult) -> None:
    """Raise ``NonFiniteError`` naming the first NaN/inf observation or reward."""
    for name, arr in (
        ("observation", res.final_obs),
        ("observation", res.obs),
        ("reward", res.rewards),
    ):
        if not np.isfinite(arr).all():
            where = tuple(int(x) for x in np.argwhere(~np.isfinite(arr))[0])
            loc = f"world {where[0]}, drone_{where[1]}" + (
                f", feature {where[2]}" if len(where) > 2 else ""
            )
            raise NonFiniteError(f"non-finite {name} at {loc}: {arr[where]!r}")


def episode_dicts(res: StepResult, tick: int, n_worlds: int) -> list[dict[str, Any]]:
    """Plain-data team statistics (paper units) of the episodes that ended in ``res``.

    With ``world.episode_draws``, the values drawn for each episode too.
    """
    ep = res.episodes
    keys = [*EPISODE_KEYS, *(k for k in ALL_DRAW_KEYS if k in ep)]
    out = []
    for j in range(len(ep["world"])):
        d: dict[str, Any] = {k: ep[k][j].item() for k in keys}
        d["world"] = int(ep["world"][j])
        d["tick"] = tick
        d["world_steps"] = tick * n_worlds
        d["drone_returns"] = [float(x) for x in ep["drone_returns"][j]]
        out.append(d)
    return out


MAX_PARAMETER = 1e6
"""A weight beyond this is a diverged network, even while its losses are finite (a learning
rate of 1e30 gives finite losses and weights of 1e30, then NaN action probabilities)."""


def check_policy_is_finite(model: OnPolicyAlgorithm) -> None:
    """Raise ``NonFiniteError`` if an update left the policy unusable.

    Losses are checked inside ``train()``; here the parameters (finite and below
    ``MAX_PARAMETER``) and the action probabilities on the current observations, so that a
    checkpoint is only ever written from a model that can still act.
    """
    with th.no_grad():
        for name, param in model.policy.named_parameters():
            if not bool(th.isfinite(param).all()) or float(param.abs().max()) > MAX_PARAMETER:
                top = float(param.abs().max())
                raise NonFiniteError(
                    f"parameter {name} is non-finite or diverged (max |w| {top:.3g})"
                )
        obs = obs_as_tensor(model._last_obs, model.device)  # type: ignore[arg-type]
        dist = model.policy.get_distribution(obs).distribution
        probs = getattr(dist, "probs", None)
        if probs is not None and not bool(th.isfinite(probs).all()):
            raise NonFiniteError("action probabilities are not finite after the update")
