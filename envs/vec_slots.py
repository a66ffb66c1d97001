"""What SB3's ``get_attr``/``set_attr``/``env_method`` mean for the worlds of a batched core.

An SB3 ``VecEnv`` is a list of sub-envs, and ``indices`` picks some of them. In the lockstep
views (``envs.vec_env``) a sub-env is one world of a ``BatchedSearchWorld`` (seen by one
drone), so ``indices`` picks worlds:

* ``get_attr(name)``: a per-world array of the core (``PER_WORLD``: positions, found flags,
  step counts, ...) gives each selected world's row (a copy); any other attribute is shared
  by all worlds and given once per selected world (``render_mode`` is None).
* ``set_attr(name, value)``: a per-world array is set in the selected worlds' rows only; a
  shared attribute can only be set for all worlds at once (``indices=None``).
* ``env_method("reset")``: starts a new episode in the selected worlds only (the others go
  on) and returns, per index, Gymnasium's ``(observation, info)`` of the view's drone, as
  ``DummyVecEnv`` does. It cannot take a seed: the worlds share their random streams (seed
  them with ``VecEnv.seed`` and a full ``reset``). ``env_method("render")`` returns None.
  Any other method is a method of the whole core: it runs once, for ``indices=None`` only,
  and its result is given once per world.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from dronesearch.envs.core import BatchedSearchWorld

PER_WORLD = (
    "pos",
    "heading",
    "speed",
    "yaw",
    "operative",
    "targets",
    "found",
    "estimates",
    "t",
    "ended",
    "team_return",
    "drone_returns",
    "crashes",
    "coverage",
)
"""Arrays of ``BatchedSearchWorld`` whose first axis is the world."""


class WorldResetter(Protocol):
    """What resets some worlds of a lockstep world (``LockstepWorld.reset_worlds``)."""

    world: BatchedSearchWorld

    def reset_worlds(self, worlds: Sequence[int]) -> np.ndarray:
        """Start new episodes in ``worlds``; returns their observations (M, N, D)."""
        ...


def _all_worlds(worlds: Sequence[int], n_worlds: int) -> bool:
    return sorted(set(worlds)) == list(range(n_worlds))


def get_world_attr(world: BatchedSearchWorld, name: str, worlds: Sequence[int]) -> list[Any]:
    """``get_attr`` of the selected worlds (see the module docstring).

    :raises AttributeError: the core has no such attribute (SB3's ``has_attr`` relies on it).
    """
    if name == "render_mode":
        return [None] * len(worlds)
    value = getattr(world, name)
    if name in PER_WORLD and isinstance(value, np.ndarray):
        return [value[b].copy() for b in worlds]
    return [value] * len(worlds)


def set_world_attr(world: BatchedSearchWorld, name: str, value: Any, worlds: Sequence[int]) -> None:
    """``set_attr`` of the selected worlds (see the module docstring).

    :raises ValueError: a shared attribute with ``indices`` that leave some worlds out.
    """
    current = getattr(world, name, None)
    if name in PER_WORLD and isinstance(current, np.ndarray):
        current[list(worlds)] = value
        return
    if not _all_worlds(worlds, world.n_worlds):
        raise ValueError(
            f"{name!r} is shared by all {world.n_worlds} worlds of the batched core: "
            "set it with indices=None"
        )
    setattr(world, name, value)


def call_world_method(
    joint: WorldResetter,
    name: str,
    args: tuple[Any, ...],
    kwargs: dict[str, Any],
    worlds: Sequence[int],
    drones: Sequence[int],
) -> list[Any]:
    """``env_method`` of the selected worlds; ``drones[j]`` is the drone seen at index j.

    :raises ValueError: a seed for ``reset``, or a whole-core method with partial ``indices``.
    """
    world = joint.world
    if name == "reset":
        if args or kwargs.get("seed") is not None:
            raise ValueError(
                "env_method('reset') cannot seed single worlds: the worlds share their random "
                "streams; call seed(s) and then reset() on the view to reseed them all"
            )
        unique = sorted(set(worlds))
        obs = joint.reset_worlds(unique) if unique else np.empty((0,))
        row = {b: k for k, b in enumerate(unique)}
        return [(obs[row[b], d].copy(), {}) for b, d in zip(worlds, drones, strict=True)]
    if name == "render":
        return [None] * len(worlds)
    method = getattr(world, name)
    if not _all_worlds(worlds, world.n_worlds):
        raise ValueError(
            f"env_method({name!r}) is a method of the whole batched core (all "
            f"{world.n_worlds} worlds at once): call it with indices=None"
        )
    result = method(*args, **kwargs)
    return [result] * len(worlds)
