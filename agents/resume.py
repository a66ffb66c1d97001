"""What an SB3 model needs to continue a run exactly, saved and restored outside ``learn()``.

``OnPolicyAlgorithm.save`` keeps the parameters and optimizer states, but a lockstep run
also needs the counters ``learn()`` would carry from one call to the next: timesteps and
updates (schedules and logging), the last observation and episode starts (the rollout goes
on where it stopped), the episode-info buffers (rolling means) and the progress remaining
(the learning-rate and entropy schedules). ``agents.coordinator.Coordinator.state_dict``
stores these per model; ``identity_today`` reads a saved run's configs through today's types
so that the coordinator can compare them with its own.
"""

from __future__ import annotations

import contextlib
import io
from typing import Any

import numpy as np
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm

from dronesearch.agents.config import LearnerConfig
from dronesearch.envs.config import WorldConfig


def save_model(model: OnPolicyAlgorithm) -> bytes:
    """The model as an SB3 zip (parameters and optimizer states), in memory."""
    buf = io.BytesIO()
    model.save(buf)
    return buf.getvalue()


def model_counters(model: OnPolicyAlgorithm) -> dict[str, Any]:
    """The model's counters between rollouts, copied (picklable)."""
    return {
        "num_timesteps": model.num_timesteps,
        "n_updates": model._n_updates,
        "last_obs": np.array(model._last_obs, copy=True),
        "last_episode_starts": np.array(model._last_episode_starts, copy=True),
        "ep_info_buffer": list(model.ep_info_buffer or []),
        "ep_success_buffer": list(model.ep_success_buffer or []),
        "progress_remaining": model._current_progress_remaining,
    }


def restore_model(model: OnPolicyAlgorithm, blob: bytes, counters: dict[str, Any]) -> None:
    """Load ``save_model``'s zip and ``model_counters``' counters into ``model`` in place."""
    model.set_parameters(io.BytesIO(blob), exact_match=True, device=model.device)  # type: ignore[arg-type]
    model.num_timesteps, model._n_updates = counters["num_timesteps"], counters["n_updates"]
    model._last_obs = counters["last_obs"].copy()
    model._last_episode_starts = counters["last_episode_starts"].copy()
    assert model.ep_info_buffer is not None and model.ep_success_buffer is not None
    model.ep_info_buffer.clear()
    model.ep_info_buffer.extend(counters["ep_info_buffer"])
    model.ep_success_buffer.clear()
    model.ep_success_buffer.extend(counters["ep_success_buffer"])
    model._current_progress_remaining = counters["progress_remaining"]


def identity_today(identity: dict[str, Any]) -> dict[str, Any]:
    """A saved identity with its configs read through today's types.

    A key added since, with its default, is no change (as
    ``experiment.rundir.check_resumable`` does).
    """
    out = dict(identity)
    for key, model in (("world", WorldConfig), ("learner", LearnerConfig)):
        with contextlib.suppress(ValueError, TypeError):
            out[key] = model.model_validate(out[key]).model_dump(mode="json")
    return out
