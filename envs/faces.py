"""Helpers shared by the Gymnasium and PettingZoo faces of the world."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from envs.config import WorldConfig
from envs.core import EPISODE_KEYS, N_ACTIONS

RENDER_MODES = ["rgb_array", "human"]
RENDER_FPS = 10


def resolve_world_config(
    config: WorldConfig | Mapping[str, Any] | None, overrides: Mapping[str, Any]
) -> WorldConfig:
    """A ``WorldConfig`` from a config (object or dict) plus keyword overrides.

    Overrides are world keys (``n_drones=2``); a dict value merges into its section
    (``camera={"fov_deg": 90}`` keeps the other camera fields).

    :raises ValueError: (pydantic's ``ValidationError``) naming the bad key and value.
    """
    if isinstance(config, WorldConfig):
        data: dict[str, Any] = config.model_dump()
    elif config is None:
        data = {}
    elif isinstance(config, Mapping):
        data = dict(config)
    else:
        raise TypeError(f"config must be a WorldConfig, a mapping or None, got {type(config)}")
    for key, value in overrides.items():
        if isinstance(value, Mapping) and isinstance(data.get(key), Mapping):
            data[key] = {**data[key], **value}
        else:
            data[key] = value
    if not overrides and isinstance(config, WorldConfig):
        return config
    return WorldConfig.model_validate(data)


def check_action(agent: str, action: Any) -> int:
    """One drone's action as an int, or ``ValueError`` naming the drone and the value."""
    a = np.asarray(action)
    ok = a.size == 1 and (
        a.dtype.kind in "iu" or (a.dtype.kind == "f" and bool(np.isfinite(a)) and a == np.round(a))
    )
    if ok and 0 <= int(a.reshape(())) < N_ACTIONS:
        return int(a.reshape(()))
    raise ValueError(
        f"action of {agent} must be an integer in [0, {N_ACTIONS - 1}], got {action!r}"
        f" (dtype {a.dtype}, shape {a.shape})"
    )


def team_stats(episodes: Mapping[str, np.ndarray], row: int = 0) -> dict[str, Any]:
    """Plain-Python team statistics of one ended episode (``envs.core.EPISODE_KEYS``)."""
    return {key: episodes[key][row].item() for key in EPISODE_KEYS}
