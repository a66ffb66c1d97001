"""The six actions of a drone and the check of a joint action array (``envs.core``)."""

from __future__ import annotations

import numpy as np

ACTION_NAMES = ("north", "east", "south", "west", "yaw_left", "yaw_right")
N_ACTIONS = len(ACTION_NAMES)


def check_actions(actions: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """A (worlds, drones) integer action array, or ``ValueError`` naming the bad drone.

    Integer arrays pass as they are (one reduction on the common int64 path); whole-valued
    floats and object arrays of ints are converted to int64.
    """
    a = np.asarray(actions)
    if a.shape != shape:
        raise ValueError(f"actions must have shape {shape} (worlds, drones), got {a.shape}")
    # One reduction checks both ends: viewed as unsigned, negative integers are huge.
    if a.dtype == np.int64 and a.view(np.uint64).max() < N_ACTIONS:
        return a
    if a.dtype.kind in "iu" and a.min() >= 0 and a.max() < N_ACTIONS:
        return a
    if a.dtype.kind in "iu":
        bad = (a < 0) | (a >= N_ACTIONS)
    elif a.dtype.kind == "f":
        bad = ~np.isin(a, np.arange(N_ACTIONS))  # NaN, fractions and out-of-range values
        if not bad.any():
            return a.astype(np.int64)
    elif a.dtype.kind == "O":  # e.g. a list mixing ints and None
        ok = [isinstance(v, int | np.integer) and not isinstance(v, bool) for v in a.flat]
        bad = ~np.reshape(ok, a.shape)
        if not bad.any():
            return check_actions(a.astype(np.int64), shape)
    else:  # strings, booleans: every entry has the wrong type
        bad = np.ones(a.shape, dtype=bool)
    wi, di = (int(i) for i in np.argwhere(bad)[0])
    value = a[wi, di, ...].item()  # a plain Python value, for a readable repr
    raise ValueError(
        f"action of drone_{di} in world {wi} is {value!r} (dtype {a.dtype}); allowed: "
        f"integers 0..{N_ACTIONS - 1} ({', '.join(ACTION_NAMES)})"
    )
