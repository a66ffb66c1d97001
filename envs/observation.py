"""Per-drone local observations: named feature groups, their layout and their builder.

Each drone sees only itself and what the team has found; no drone observes another.
Layout (indices for the default ``features: [paper]``; groups follow the config order):

=====  ==============  ====  ====  ============================================================
index  name            min   max   meaning
=====  ==============  ====  ====  ============================================================
0      x               0     1     own east position / area width (clipped to the area)
1      y               0     1     own north position / area height (clipped to the area)
2      motion_cos      -1    1     cos of the direction of motion (0 rad = east)
3      motion_sin      -1    1     sin of the direction of motion
4      speed           0     2     own speed / commanded speed (0 while hovering)
5      yaw_cos         -1    1     cos of the camera yaw
6      yaw_sin         -1    1     sin of the camera yaw
7      wall_west       0     1     distance to the west wall, capped at the cap, / cap
8      wall_east       0     1     distance to the east wall, capped, / cap
9      wall_south      0     1     distance to the south wall, capped, / cap
10     wall_north      0     1     distance to the north wall, capped, / cap
11     found_fraction  0     1     targets the team has found / number of targets
=====  ==============  ====  ====  ============================================================

``time`` adds one value, ``battery_left`` in [0, 1]: 1 - step / max_steps.
``coverage`` adds rows x cols values in {0, 1}, ``coverage_r{row}_c{col}`` (row 0 at the south
wall, column 0 at the west wall): 1 if this drone's own camera has swept the cell's centre in
this episode. The test ``tests/test_observation.py`` checks this table against the code.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from envs.config import WorldConfig

if TYPE_CHECKING:
    from envs.core import BatchedSearchWorld

PAPER_FEATURES: tuple[tuple[str, float, float], ...] = (
    ("x", 0.0, 1.0),
    ("y", 0.0, 1.0),
    ("motion_cos", -1.0, 1.0),
    ("motion_sin", -1.0, 1.0),
    ("speed", 0.0, 2.0),
    ("yaw_cos", -1.0, 1.0),
    ("yaw_sin", -1.0, 1.0),
    ("wall_west", 0.0, 1.0),
    ("wall_east", 0.0, 1.0),
    ("wall_south", 0.0, 1.0),
    ("wall_north", 0.0, 1.0),
    ("found_fraction", 0.0, 1.0),
)


@dataclass(frozen=True)
class FeatureSlot:
    """One index of the observation vector."""

    index: int
    name: str
    group: str
    low: float
    high: float


def observation_layout(cfg: WorldConfig) -> list[FeatureSlot]:
    """Every index of a drone's observation, in order, with its bounds."""
    slots: list[FeatureSlot] = []

    def add(name: str, group: str, low: float, high: float) -> None:
        slots.append(FeatureSlot(len(slots), name, group, low, high))

    for group in cfg.observation.features:
        if group == "paper":
            for name, low, high in PAPER_FEATURES:
                add(name, group, low, high)
        elif group == "time":
            add("battery_left", group, 0.0, 1.0)
        elif group == "coverage":
            rows, cols = cfg.grid_shape
            for r in range(rows):
                for c in range(cols):
                    add(f"coverage_r{r}_c{c}", group, 0.0, 1.0)
    return slots


def feature_index(cfg: WorldConfig, name: str) -> int:
    """Index of a named feature, for policies that read the observation (the baselines)."""
    for slot in observation_layout(cfg):
        if slot.name == name:
            return slot.index
    raise KeyError(f"observation has no feature {name!r} with features {cfg.observation.features}")


def observation_bounds(cfg: WorldConfig) -> tuple[np.ndarray, np.ndarray]:
    """Low and high bounds of one drone's observation, float32."""
    layout = observation_layout(cfg)
    low = np.array([s.low for s in layout], dtype=np.float32)
    high = np.array([s.high for s in layout], dtype=np.float32)
    return low, high


def build_observations(world: BatchedSearchWorld) -> np.ndarray:
    """Observations of every drone in every world, shape (B, N, D), float32."""
    cfg = world.cfg
    parts: list[np.ndarray] = []
    for group in cfg.observation.features:
        if group == "paper":
            parts.append(_paper_features(world))
        elif group == "time":
            left = 1.0 - world.t / cfg.max_steps
            parts.append(np.broadcast_to(left[:, None, None], (world.n_worlds, cfg.n_drones, 1)))
        elif group == "coverage":
            assert world.coverage is not None
            parts.append(world.coverage)
    return np.concatenate(parts, axis=2, dtype=np.float32)


def _paper_features(world: BatchedSearchWorld) -> np.ndarray:
    cfg = world.cfg
    w, h = cfg.area_width_m, cfg.area_height_m
    cap = cfg.observation.wall_distance_cap_m
    x = np.clip(world.pos[..., 0], 0.0, w)
    y = np.clip(world.pos[..., 1], 0.0, h)
    found = world.found.mean(axis=1)
    feats = np.stack(
        (
            x / w,
            y / h,
            np.cos(world.heading),
            np.sin(world.heading),
            np.minimum(world.speed / cfg.speed_mps, 2.0),
            np.cos(world.yaw),
            np.sin(world.yaw),
            np.minimum(x, cap) / cap,
            np.minimum(w - x, cap) / cap,
            np.minimum(y, cap) / cap,
            np.minimum(h - y, cap) / cap,
            np.broadcast_to(found[:, None], x.shape),
        ),
        axis=2,
    )
    return feats
