"""Masked on-policy learning: SB3's A2C and PPO with a per-slot mask in the rollout buffer.

Why this exists: in the shared world a drone that crashes ends *its* episode (terminal, no
bootstrap, as the paper counts a crash), but its world goes on until every other drone is
done. SB3's ``RolloutBuffer`` has no notion of such slots: every (step, world) entry enters
the loss, so the steps between a drone's crash and its world's reset would train the
drone's networks on transitions it never made (frozen observations, reward 0). The buffer
here stores a mask per slot (1 = the drone was operative when it acted, 0 = it crashed
earlier and its world has not reset yet) and the ``train()`` methods weight every per-sample
loss term (policy, value, entropy; PPO's clip statistics and KL too) by the mask and
normalise by the mask sum, so masked slots carry exactly zero gradient and do not dilute the
batch. Advantage normalisation, when on, uses unmasked samples only.

Two options of the A2C update, both off by default (stock SB3's update): ``loss_reduction=
"sum"`` multiplies the loss by the number of unmasked samples (each term summed over them
instead of averaged: the paper's Algorithm 2 accumulates its samples' gradients), and
``max_grad_norm=inf`` skips the gradient clip (``LearnerConfig.max_grad_norm: null``).

With nothing masked both algorithms compute what stock SB3 computes (``tests/test_masked.py``
checks parameters after an update against stock ``A2C``/``PPO``). Returns and advantages
need no change: a crash is a ``done`` for the drone's view, which cuts the bootstrap, so a
masked slot never leaks into an unmasked slot's return.

Saved zips do not mention these classes (the buffer class is left out of the saved data),
so ``stable_baselines3.A2C.load``/``PPO.load`` read them with no import of this module.
"""

from __future__ import annotations

import math
from collections.abc import Generator
from typing import Any, NamedTuple

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3 import A2C, PPO
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm
from stable_baselines3.common.vec_env import VecNormalize


class NonFiniteError(FloatingPointError):
    """A loss or an observation became NaN or infinite; training stops before any update."""


class MaskedRolloutBufferSamples(NamedTuple):
    """SB3's ``RolloutBufferSamples`` plus the mask of each sample (1.0 counts, 0.0 not)."""

    observations: th.Tensor
    actions: th.Tensor
    old_values: th.Tensor
    old_log_prob: th.Tensor
    advantages: th.Tensor
    returns: th.Tensor
    masks: th.Tensor


class MaskedRolloutBuffer(RolloutBuffer):
    """``RolloutBuffer`` with a mask per (step, env) slot, passed to ``add(..., mask=)``."""

    masks: np.ndarray

    def reset(self) -> None:
        """Empty the buffer; every slot counts until ``add`` says otherwise."""
        self.masks = np.ones((self.buffer_size, self.n_envs), dtype=np.float32)
        super().reset()

    def add(
        self,
        obs: np.ndarray,
        action: np.ndarray,
        reward: np.ndarray,
        episode_start: np.ndarray,
        value: th.Tensor,
        log_prob: th.Tensor,
        mask: np.ndarray | None = None,
    ) -> None:
        """Store one step as SB3 does, plus its mask (n_envs,) (None = all count)."""
        self.masks[self.pos] = 1.0 if mask is None else np.asarray(mask, dtype=np.float32)
        super().add(obs, action, reward, episode_start, value, log_prob)

    def get(  # type: ignore[override]
        self, batch_size: int | None = None
    ) -> Generator[MaskedRolloutBufferSamples, None, None]:
        """SB3's sampler (same permutation), with the masks flattened alongside."""
        if not self.generator_ready:
            self.masks = self.swap_and_flatten(self.masks)
        yield from super().get(batch_size)  # type: ignore[misc]

    def _get_samples(  # type: ignore[override]
        self, batch_inds: np.ndarray, env: VecNormalize | None = None
    ) -> MaskedRolloutBufferSamples:
        base = super()._get_samples(batch_inds, env)
        return MaskedRolloutBufferSamples(
            *base, masks=self.to_torch(self.masks[batch_inds].flatten())
        )

    def flat_mask(self) -> np.ndarray:
        """The mask as a flat boolean array in the order of ``values``/``returns``."""
        m = self.masks if self.generator_ready else self.swap_and_flatten(self.masks)
        return m.reshape(-1) > 0


def _mean(x: th.Tensor, m: th.Tensor, total: th.Tensor) -> th.Tensor:
    """Mask-weighted mean; equals ``x.mean()`` when every mask is 1."""
    return (x * m).sum() / total


def _normalize(adv: th.Tensor, m: th.Tensor, total: th.Tensor) -> th.Tensor:
    """Advantage normalisation over unmasked samples (unbiased std, as ``Tensor.std``)."""
    mean = _mean(adv, m, total)
    var = ((adv - mean) ** 2 * m).sum() / (total - 1)
    return (adv - mean) / (var.sqrt() + 1e-8)


def _check_finite(loss: th.Tensor, parts: dict[str, th.Tensor]) -> None:
    if not bool(th.isfinite(loss)):
        detail = ", ".join(f"{k} {float(v.detach()):.4g}" for k, v in parts.items())
        msg = f"non-finite loss {float(loss.detach())} ({detail}); no update was made"
        raise NonFiniteError(msg)


def _explained_variance(algo: OnPolicyAlgorithm) -> float:
    buf = algo.rollout_buffer
    keep = buf.flat_mask() if isinstance(buf, MaskedRolloutBuffer) else slice(None)
    y_pred, y_true = buf.values.flatten()[keep], buf.returns.flatten()[keep]
    var_y = np.var(y_true) if y_true.size else 0.0
    return float("nan") if var_y == 0 else float(1 - np.var(y_true - y_pred) / var_y)


class _MaskedSetup:
    """Mixin: always build a ``MaskedRolloutBuffer`` and keep it out of saved zips."""

    rollout_buffer_class: type[RolloutBuffer] | None

    def _setup_model(self) -> None:
        if self.rollout_buffer_class is None:
            self.rollout_buffer_class = MaskedRolloutBuffer
        if not issubclass(self.rollout_buffer_class, MaskedRolloutBuffer):
            raise TypeError("masked algorithms need a MaskedRolloutBuffer subclass")
        super()._setup_model()  # type: ignore[misc]

    def _excluded_save_params(self) -> list[str]:
        # Leave the buffer class out of the zip: plain A2C.load/PPO.load then read it without
        # importing this module (and rebuild SB3's own RolloutBuffer).
        return [*super()._excluded_save_params(), "rollout_buffer_class"]  # type: ignore[misc]

    def _clip_gradients(self) -> None:
        """SB3's gradient clip, skipped with ``max_grad_norm = inf`` (no clipping)."""
        max_norm: float = self.max_grad_norm  # type: ignore[attr-defined]
        if math.isfinite(max_norm):
            th.nn.utils.clip_grad_norm_(self.policy.parameters(), max_norm)  # type: ignore[attr-defined]


class MaskedA2C(_MaskedSetup, A2C):
    """SB3 ``A2C`` whose update ignores masked slots (see the module docstring).

    :param loss_reduction: ``"mean"`` (SB3): each loss term is the mean over the unmasked
        samples. ``"sum"``: the whole loss (policy, value and entropy terms) is multiplied by
        the number of unmasked samples n, i.e. each term is their sum, as the paper's
        Algorithm 2 accumulates per-sample gradients: n times the ``"mean"`` gradient before
        clipping. The logged losses stay means (comparable across both).
    """

    rollout_buffer: MaskedRolloutBuffer

    def __init__(self, *args: Any, loss_reduction: str = "mean", **kwargs: Any) -> None:
        if loss_reduction not in ("mean", "sum"):
            raise ValueError(f"loss_reduction must be 'mean' or 'sum', got {loss_reduction!r}")
        self.loss_reduction = loss_reduction
        super().__init__(*args, **kwargs)

    def train(self) -> None:
        """One gradient step over the rollout, each loss term a mask-weighted mean (or sum)."""
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        for data in self.rollout_buffer.get(batch_size=None):
            m = data.masks
            n_valid = float(m.sum())
            total = m.sum().clamp(min=1.0)  # an all-masked rollout gives zero losses
            actions = data.actions
            if isinstance(self.action_space, spaces.Discrete):
                actions = actions.long().flatten()
            values, log_prob, entropy = self.policy.evaluate_actions(data.observations, actions)
            values = values.flatten()
            advantages = data.advantages
            if self.normalize_advantage and n_valid > 1:
                advantages = _normalize(advantages, m, total)
            policy_loss = -_mean(advantages * log_prob, m, total)
            value_loss = _mean((data.returns - values) ** 2, m, total)
            entropy_loss = -_mean(-log_prob if entropy is None else entropy, m, total)
            loss = policy_loss + self.ent_coef * entropy_loss + self.vf_coef * value_loss
            if self.loss_reduction == "sum":
                loss = loss * n_valid  # every term summed over the unmasked samples
            _check_finite(
                loss, {"policy": policy_loss, "value": value_loss, "entropy": entropy_loss}
            )
            if n_valid > 0:  # a rollout with every slot masked makes no update at all
                self.policy.optimizer.zero_grad()
                loss.backward()
                self._clip_gradients()
                self.policy.optimizer.step()

        self._n_updates += 1
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/explained_variance", _explained_variance(self))
        self.logger.record("train/entropy_loss", entropy_loss.item())
        self.logger.record("train/policy_loss", policy_loss.item())
        self.logger.record("train/value_loss", value_loss.item())
        self.logger.record("train/masked_fraction", 1.0 - n_valid / max(m.numel(), 1))


class MaskedPPO(_MaskedSetup, PPO):
    """SB3 ``PPO`` whose update ignores masked slots (see the module docstring).

    Minibatches are SB3's (same permutation); each is normalised by its own mask sum, and a
    minibatch with no unmasked sample is skipped (no optimizer step, which would otherwise
    still move Adam's moments).
    """

    rollout_buffer: MaskedRolloutBuffer

    def train(self) -> None:
        """PPO's epochs over minibatches, each loss term a mask-weighted mean."""
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        clip_range = self.clip_range(self._current_progress_remaining)  # type: ignore[operator]
        clip_range_vf = None
        if self.clip_range_vf is not None:
            clip_range_vf = self.clip_range_vf(self._current_progress_remaining)  # type: ignore[operator]

        entropy_losses: list[float] = []
        pg_losses: list[float] = []
        value_losses: list[float] = []
        clip_fractions: list[float] = []
        approx_kl_divs: list[float] = []
        loss = th.zeros(())
        continue_training = True
        for epoch in range(self.n_epochs):
            approx_kl_divs = []
            for data in self.rollout_buffer.get(self.batch_size):
                m = data.masks
                total = m.sum()
                if float(total) == 0:
                    continue
                actions = data.actions
                if isinstance(self.action_space, spaces.Discrete):
                    actions = data.actions.long().flatten()
                values, log_prob, entropy = self.policy.evaluate_actions(data.observations, actions)
                values = values.flatten()
                advantages = data.advantages
                if self.normalize_advantage and len(advantages) > 1 and float(total) > 1:
                    advantages = _normalize(advantages, m, total)

                ratio = th.exp(log_prob - data.old_log_prob)
                policy_loss_1 = advantages * ratio
                policy_loss_2 = advantages * th.clamp(ratio, 1 - clip_range, 1 + clip_range)
                policy_loss = -_mean(th.min(policy_loss_1, policy_loss_2), m, total)
                pg_losses.append(policy_loss.item())
                clipped = (th.abs(ratio - 1) > clip_range).float()
                clip_fractions.append(_mean(clipped, m, total).item())

                if clip_range_vf is None:
                    values_pred = values
                else:
                    values_pred = data.old_values + th.clamp(
                        values - data.old_values, -clip_range_vf, clip_range_vf
                    )
                value_loss = _mean((data.returns - values_pred) ** 2, m, total)
                value_losses.append(value_loss.item())
                entropy_loss = -_mean(-log_prob if entropy is None else entropy, m, total)
                entropy_losses.append(entropy_loss.item())
                loss = policy_loss + self.ent_coef * entropy_loss + self.vf_coef * value_loss
                _check_finite(
                    loss, {"policy": policy_loss, "value": value_loss, "entropy": entropy_loss}
                )

                with th.no_grad():
                    log_ratio = log_prob - data.old_log_prob
                    approx_kl_div = (
                        _mean((th.exp(log_ratio) - 1) - log_ratio, m, total).cpu().numpy()
                    )
                    approx_kl_divs.append(float(approx_kl_div))
                if self.target_kl is not None and approx_kl_div > 1.5 * self.target_kl:
                    continue_training = False
                    if self.verbose >= 1:
                        print(f"Early stopping at epoch {epoch}: approx KL {approx_kl_div:.2f}")
                    break

                self.policy.optimizer.zero_grad()
                loss.backward()
                self._clip_gradients()
                self.policy.optimizer.step()

            self._n_updates += 1
            if not continue_training:
                break

        self.logger.record("train/entropy_loss", _safe_mean(entropy_losses))
        self.logger.record("train/policy_gradient_loss", _safe_mean(pg_losses))
        self.logger.record("train/value_loss", _safe_mean(value_losses))
        self.logger.record("train/approx_kl", _safe_mean(approx_kl_divs))
        self.logger.record("train/clip_fraction", _safe_mean(clip_fractions))
        self.logger.record("train/loss", loss.item())
        self.logger.record("train/explained_variance", _explained_variance(self))
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/clip_range", clip_range)
        if clip_range_vf is not None:
            self.logger.record("train/clip_range_vf", clip_range_vf)


def _safe_mean(xs: list[float]) -> float:
    return float(np.mean(xs)) if xs else float("nan")


MASKED_ALGOS: dict[str, type[OnPolicyAlgorithm]] = {"A2C": MaskedA2C, "PPO": MaskedPPO}
"""Masked algorithm class by SB3 name."""
PLAIN_ALGOS: dict[str, type[OnPolicyAlgorithm]] = {"A2C": A2C, "PPO": PPO}
"""Stock SB3 class by name (what ``load`` of a saved zip needs)."""
