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
wall, column 0 at the west wall): 1 if this drone's own camera has swept the cell's centre (its
probe point, ``observation.coverage_probe``) in this episode. ``frontier`` adds four values
from the same memory, for a policy that searches closed-loop: ``frontier_cos`` and
``frontier_sin`` (in [-1, 1]), the direction from the drone to the centre (or with
``observation.frontier_target: probe`` the probe point) of the nearest cell its own camera
has not swept (with ``observation.coverage_probe: wall`` an edge cell counts as
swept only once the camera has seen its point on the wall); ``frontier_distance`` (in [0, 1]),
that distance over the area's diagonal; ``swept_fraction`` (in [0, 1]), the share of
cells it has swept. With every cell swept the first three are 0.
``frontier_bearing`` adds ``frontier_bearing_cos`` and ``frontier_bearing_sin`` (in [-1, 1]):
the direction to that same cell relative to the camera's yaw (cos 1: in the middle of the
view; sin > 0: to its left, counter-clockwise), 0 with every cell swept. The world-frame
direction and the yaw are both in the observation already, but turning toward the cell
needs their cross product, which a ReLU network has to learn; this hands it over.
``stagnation`` adds ``steps_since_new_cell`` (in [0, 1]): the steps since this drone's own
memory last gained a cell (0 on the step it does, and at the start), over
``observation.stagnation_steps``, capped at 1 (or with ``observation.stagnation_wrap``
wrapped round: the count modulo ``stagnation_steps``, over it). A deterministic policy whose
observation repeats goes round the same loop for ever; this value grows while a drone goes
round without sweeping anything new, so what it sees changes and it can learn to leave (it
keeps counting once the drone has swept every cell).
``wind`` adds ``wind_east`` and ``wind_north`` in [-2, 2]: the wind blowing in the drone's
world on the last step (``world.wind``: mean plus gust, m/s) / commanded speed, clipped; 0
without wind.
``prior`` adds five values in [0, 1] from the target prior (``world.targets_prior``, uniform
without one; ``envs.prior``; with ``episode_draws.targets_prior`` the world's current drawn
prior) and this drone's own memory: ``prior_north``, ``prior_east``,
``prior_south`` and ``prior_west``, the share of the prior mass of the cells it has not swept
that lies in each quarter-plane around it (a cell is north if its centre is more north of the
drone than east or west of it; 0 once nothing is left), and ``prior_unswept``, that mass
itself (1 at the start less what the first look swept). The prior is information the team is
given, as a search-and-rescue planner is; the quarters point a drone at the likely unswept
places, the mass tells how much of the likely area it still has to see.
The test ``tests/test_observation.py`` checks this table against the code.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from dronesearch.envs.camera import cell_centres, cell_probes
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.prior import PRIOR_FEATURES, prior_features


class WorldArrays(Protocol):
    """The world state an observation is built from (``envs.core.WorldArrays`` has it).

    B worlds, N drones, T targets; the builder reads these arrays and nothing else.
    """

    cfg: WorldConfig
    pos: np.ndarray
    """(B, N, 2) drone positions, m."""
    speed: np.ndarray
    """(B, N) speeds, m/s."""
    heading_cs: np.ndarray
    """(2, B, N) cosine and sine of the direction of motion."""
    yaw_cs: np.ndarray
    """(2, B, N) cosine and sine of the camera yaw."""
    found: np.ndarray
    """(B, T) targets found so far."""
    t: np.ndarray
    """(B,) steps taken in the episode."""
    coverage: np.ndarray | None
    """(B, N, cells) each drone's swept cells, if ``coverage`` or ``frontier`` is on."""
    steps_since_new_cell: np.ndarray | None
    """(B, N) steps since each drone's memory last gained a cell, if ``stagnation`` is on."""
    wind_mps: np.ndarray
    """(B, 2) the wind (east, north) of the last step, m/s."""

    @property
    def prior_cells(self) -> np.ndarray | None:
        """(B, cells) each world's drawn target prior per cell (``episode_draws``), or None."""


KINEMATICS: tuple[tuple[str, float, float], ...] = (
    ("x", 0.0, 1.0),
    ("y", 0.0, 1.0),
    ("motion_cos", -1.0, 1.0),
    ("motion_sin", -1.0, 1.0),
    ("speed", 0.0, 2.0),
    ("yaw_cos", -1.0, 1.0),
    ("yaw_sin", -1.0, 1.0),
)
"""A drone's normalized kinematics (name, low, high): the head of its observation and its
block of the global state (``envs.state``)."""

PAPER_FEATURES: tuple[tuple[str, float, float], ...] = (
    *KINEMATICS,
    ("wall_west", 0.0, 1.0),
    ("wall_east", 0.0, 1.0),
    ("wall_south", 0.0, 1.0),
    ("wall_north", 0.0, 1.0),
    ("found_fraction", 0.0, 1.0),
)


FRONTIER_FEATURES: tuple[tuple[str, float, float], ...] = (
    ("frontier_cos", -1.0, 1.0),
    ("frontier_sin", -1.0, 1.0),
    ("frontier_distance", 0.0, 1.0),
    ("swept_fraction", 0.0, 1.0),
)
"""The ``frontier`` group: the nearest cell this drone has not swept, and its share swept."""

BEARING_FEATURES: tuple[tuple[str, float, float], ...] = (
    ("frontier_bearing_cos", -1.0, 1.0),
    ("frontier_bearing_sin", -1.0, 1.0),
)
"""The ``frontier_bearing`` group: the direction to the nearest unswept cell, in the camera's
frame."""

MEMORY_GROUPS = frozenset({"coverage", "frontier", "frontier_bearing", "stagnation", "prior"})
"""Feature groups read from each drone's swept-cell memory (the world keeps it for them)."""


def needs_coverage(cfg: WorldConfig) -> bool:
    """Whether the observation reads the per-drone coverage memory."""
    return not MEMORY_GROUPS.isdisjoint(cfg.observation.features)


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
        elif group == "frontier":
            for name, low, high in FRONTIER_FEATURES:
                add(name, group, low, high)
        elif group == "frontier_bearing":
            for name, low, high in BEARING_FEATURES:
                add(name, group, low, high)
        elif group == "stagnation":
            add("steps_since_new_cell", group, 0.0, 1.0)
        elif group == "wind":
            add("wind_east", group, -2.0, 2.0)
            add("wind_north", group, -2.0, 2.0)
        elif group == "prior":
            for name, low, high in PRIOR_FEATURES:
                add(name, group, low, high)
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


class ObservationBuilder:
    """Builds every drone's observation, shape (B, N, D) float32, for one config.

    Constants are computed once. The ``paper`` features are computed feature-major, one
    contiguous (B, N) plane each (numpy is fastest there), then copied into the (B, N, D)
    result in one go; the cos and sin of heading and yaw are the world's cached
    ``heading_cs`` and ``yaw_cs``.
    """

    def __init__(self, cfg: WorldConfig) -> None:
        self.cfg = cfg
        self.dim = len(observation_layout(cfg))
        size = np.array([cfg.area_width_m, cfg.area_height_m], dtype=np.float32)
        self.size = size[:, None, None]
        self.inv_size = (1.0 / size).astype(np.float32)[:, None, None]
        self.cap = np.float32(cfg.observation.wall_distance_cap_m)
        self.inv_cap = np.float32(1.0 / cfg.observation.wall_distance_cap_m)
        self.inv_speed = np.float32(1.0 / cfg.speed_mps)
        self.per_target = np.full(cfg.n_targets, 1.0 / cfg.n_targets)
        self.inv_stagnation = np.float32(1.0 / cfg.observation.stagnation_steps)
        self.stagnation_wrap = cfg.observation.stagnation_wrap
        self.stagnation_steps = cfg.observation.stagnation_steps
        self.zero, self.two = np.float32(0), np.float32(2)  # numpy scalars are cheaper in ufuncs
        self.paper_only = cfg.observation.features == ["paper"]
        self.reads_frontier = not {"frontier", "frontier_bearing"}.isdisjoint(
            cfg.observation.features
        )
        if self.reads_frontier:
            # The centres by default, even with wall probes: pointing a drone at a probe on the
            # wall sent it out of the area (measured on the paper's world, 2 seeds of 2).
            probe = cfg.observation.frontier_target == "probe"
            aims = cell_probes(cfg) if probe else cell_centres(cfg)  # (cells, 2)
            self.aims_x, self.aims_y = aims[:, 0].copy(), aims[:, 1].copy()
            self.inv_diag = np.float32(1.0 / np.hypot(cfg.area_width_m, cfg.area_height_m))
            self.inv_cells = np.float32(1.0 / len(aims))
            self.far = np.float32(1e12)  # beyond any squared distance inside the area
            self.tiny = np.float32(1e-12)
        if "prior" in cfg.observation.features:
            self.prior_masses = cfg.prior_masses().ravel()  # row-major, as the coverage cells
            self.prior_centres = cell_centres(cfg)

    def __call__(self, world: WorldArrays, worlds: np.ndarray | None = None) -> np.ndarray:
        """Observations of all worlds, or of the worlds in the index array ``worlds``."""
        sel = slice(None) if worlds is None else worlds
        pos = world.pos[sel]
        if self.paper_only:  # the common case, one copy fewer
            return np.ascontiguousarray(self._paper(world, sel, pos))
        out = np.empty((*pos.shape[:2], self.dim), dtype=np.float32)
        frontier = np.empty(0, dtype=np.float32)  # computed once for both groups that read it
        if self.reads_frontier:
            assert world.coverage is not None
            frontier = self._frontier(world.coverage[sel], pos)
        i = 0
        for group in self.cfg.observation.features:
            if group == "paper":
                out[..., i : i + len(PAPER_FEATURES)] = self._paper(world, sel, pos)
                i += len(PAPER_FEATURES)
            elif group == "time":
                out[..., i] = (1.0 - world.t[sel] / self.cfg.max_steps)[:, None]
                i += 1
            elif group == "coverage":
                assert world.coverage is not None
                cells = world.coverage.shape[2]
                out[..., i : i + cells] = world.coverage[sel]
                i += cells
            elif group == "frontier":
                out[..., i : i + len(FRONTIER_FEATURES)] = frontier
                i += len(FRONTIER_FEATURES)
            elif group == "frontier_bearing":
                fc, fs = frontier[..., 0], frontier[..., 1]
                yc, ys = world.yaw_cs[0][sel], world.yaw_cs[1][sel]
                # cos and sin of (direction - yaw), clipped: float32 rounding can pass 1
                np.clip(fc * yc + fs * ys, -1, 1, out=out[..., i])
                np.clip(fs * yc - fc * ys, -1, 1, out=out[..., i + 1])
                i += len(BEARING_FEATURES)
            elif group == "stagnation":
                assert world.steps_since_new_cell is not None
                steps = world.steps_since_new_cell[sel]
                if self.stagnation_wrap:
                    steps = steps % self.stagnation_steps
                since = steps * self.inv_stagnation
                np.minimum(since, 1, out=out[..., i])
                i += 1
            elif group == "wind":  # the same for every drone of a world
                wind = np.clip(world.wind_mps[sel] * self.inv_speed, -self.two, self.two)
                out[..., i : i + 2] = wind[:, None, :]
                i += 2
            elif group == "prior":
                assert world.coverage is not None
                cov = world.coverage[sel]
                n_prior = len(PRIOR_FEATURES)
                masses, centres = self.prior_masses, self.prior_centres
                drawn = world.prior_cells  # each world's own prior (episode_draws)
                if drawn is not None:
                    masses = drawn[sel][:, None, :]
                out[..., i : i + n_prior] = prior_features(masses, centres, cov, pos)
                i += n_prior
        return out

    def _frontier(self, coverage: np.ndarray, pos: np.ndarray) -> np.ndarray:
        """The ``frontier`` features (M, N, 4) from the swept cells (M, N, cells) and positions.

        Swept cells are pushed out of reach by a large added distance instead of masked
        indexing (several times faster on these small arrays).
        """
        dx = self.aims_x - pos[..., 0:1]  # (M, N, cells), drone -> the cell's aim point
        dy = self.aims_y - pos[..., 1:2]
        d2 = dx * dx
        d2 += dy * dy
        d2 += coverage * self.far
        cells = coverage.shape[2]
        flat = np.argmin(d2, axis=2).ravel()  # nearest cell of each drone, then flat indices
        flat += np.arange(0, flat.size * cells, cells)
        vx = dx.reshape(-1)[flat].reshape(d2.shape[:2])
        vy = dy.reshape(-1)[flat].reshape(d2.shape[:2])
        dist = np.sqrt(vx * vx + vy * vy)
        swept = np.count_nonzero(coverage, axis=2)
        left = (swept < cells) & (dist > 0)
        inv = np.where(left, 1 / np.maximum(dist, self.tiny), self.zero)
        out = np.empty((*pos.shape[:2], len(FRONTIER_FEATURES)), dtype=np.float32)
        np.multiply(vx, inv, out=out[..., 0])
        np.multiply(vy, inv, out=out[..., 1])
        np.minimum(np.where(left, dist, self.zero) * self.inv_diag, 1, out=out[..., 2])
        np.multiply(swept, self.inv_cells, out=out[..., 3])
        return out

    def _paper(self, world: WorldArrays, sel: slice | np.ndarray, pos: np.ndarray) -> np.ndarray:
        """The ``paper`` features as a (M, N, 12) view of feature-major planes (12, M, N)."""
        planes = np.empty((len(PAPER_FEATURES), *pos.shape[:2]), dtype=np.float32)
        xy = planes[0:2]  # first in metres, clipped to the area (a crashed drone is shown on
        np.maximum(pos.transpose(2, 0, 1), self.zero, out=xy)  # the wall it crossed), then scaled
        np.minimum(xy, self.size, out=xy)
        planes[2:4] = world.heading_cs[:, sel]
        np.multiply(world.speed[sel], self.inv_speed, out=planes[4])
        np.minimum(planes[4], self.two, out=planes[4])
        planes[5:7] = world.yaw_cs[:, sel]
        walls = planes[7:11]  # west, east, south, north
        walls[0::2] = xy
        np.subtract(self.size, xy, out=walls[1::2])
        np.minimum(walls, self.cap, out=walls)
        walls *= self.inv_cap
        xy *= self.inv_size
        # found / n_targets as a product (numpy's mean over a 3-long axis is slower)
        planes[11] = (world.found[sel] @ self.per_target)[:, None]
        return planes.transpose(1, 2, 0)


def build_observations(world: WorldArrays, worlds: np.ndarray | None = None) -> np.ndarray:
    """Observations of every drone in every world (or in ``worlds``), (B, N, D) float32."""
    return ObservationBuilder(world.cfg)(world, worlds)
