"""The global state of a world, for centralized critics: layout, bounds and batched builder.

A drone observes only itself; the state is what a centralized critic (MAPPO, QMIX, ...)
may see during training: every drone's kinematics and operative flag, the team's found
flags and the time left, normalized as the observation is. Target positions are the
answer the team searches for, so they are in the state only on request (``oracle=True``).

Layout (N drones, T targets; ``drone_{i}_*`` blocks are drone-major):

====================  ====  ====  ==========================================================
name                  min   max   meaning
====================  ====  ====  ==========================================================
drone_{i}_x           0     1     east position / area width (clipped to the area)
drone_{i}_y           0     1     north position / area height (clipped to the area)
drone_{i}_motion_cos  -1    1     cos of the direction of motion (0 rad = east)
drone_{i}_motion_sin  -1    1     sin of the direction of motion
drone_{i}_speed       0     2     speed / commanded speed
drone_{i}_yaw_cos     -1    1     cos of the camera yaw
drone_{i}_yaw_sin     -1    1     sin of the camera yaw
drone_{i}_operative   0     1     1 until the drone crashes (or fails), then 0
found_{k}             0     1     target k has been found
time_left             0     1     1 - step / max_steps (the observation's ``battery_left``)
target_{k}_x          0     1     target k's east position / area width (``oracle`` only)
target_{k}_y          0     1     target k's north position / area height (``oracle`` only)
====================  ====  ====  ==========================================================
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.observation import KINEMATICS, WorldArrays


class StateArrays(WorldArrays, Protocol):
    """The world arrays the state is built from: the observation's plus two more."""

    operative: np.ndarray
    """(B, N) drone has not crashed (nor failed, with ``world.failures``)."""
    targets: np.ndarray
    """(B, T, 2) target positions, m."""


DRONE_STATE: tuple[tuple[str, float, float], ...] = (*KINEMATICS, ("operative", 0.0, 1.0))
"""One drone's block of the state: name, low, high."""


def state_layout(cfg: WorldConfig, oracle: bool = False) -> list[tuple[str, float, float]]:
    """Every index of the state vector, in order: (name, low, high)."""
    out = [
        (f"drone_{i}_{name}", lo, hi) for i in range(cfg.n_drones) for name, lo, hi in DRONE_STATE
    ]
    out += [(f"found_{k}", 0.0, 1.0) for k in range(cfg.n_targets)]
    out.append(("time_left", 0.0, 1.0))
    if oracle:
        for k in range(cfg.n_targets):
            out += [(f"target_{k}_x", 0.0, 1.0), (f"target_{k}_y", 0.0, 1.0)]
    return out


def state_bounds(cfg: WorldConfig, oracle: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Low and high bounds of the state vector, float32 (for a ``Box`` state space)."""
    layout = state_layout(cfg, oracle)
    low = np.array([lo for _, lo, _ in layout], dtype=np.float32)
    high = np.array([hi for _, _, hi in layout], dtype=np.float32)
    return low, high


class StateBuilder:
    """Builds the state of every world, (B, D_state) float32, for one config."""

    def __init__(self, cfg: WorldConfig) -> None:
        self.cfg = cfg
        self.size = np.array([cfg.area_width_m, cfg.area_height_m], dtype=np.float32)
        self.inv_speed = np.float32(1.0 / cfg.speed_mps)
        self.inv_steps = 1.0 / cfg.max_steps

    def __call__(self, world: StateArrays, oracle: bool = False) -> np.ndarray:
        """The state of every world; with ``oracle`` the target positions are appended."""
        b, n = world.pos.shape[:2]
        per = np.empty((b, n, len(DRONE_STATE)), dtype=np.float32)
        np.clip(world.pos / self.size, 0.0, 1.0, out=per[..., 0:2])
        per[..., 2:4] = world.heading_cs.transpose(1, 2, 0)
        np.minimum(world.speed * self.inv_speed, np.float32(2), out=per[..., 4])
        per[..., 5:7] = world.yaw_cs.transpose(1, 2, 0)
        per[..., 7] = world.operative
        time_left = np.clip(1.0 - world.t * self.inv_steps, 0.0, 1.0)[:, None]
        parts = [per.reshape(b, -1), world.found, time_left]
        if oracle:
            parts.append(np.clip(world.targets / self.size, 0.0, 1.0).reshape(b, -1))
        return np.concatenate(parts, axis=1, dtype=np.float32)
