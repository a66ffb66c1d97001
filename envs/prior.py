"""Where the targets are likely to be: the search's prior (``world.targets_prior``).

By default (``targets_prior: null``) targets are uniform in the area, as in the paper, and the
world draws them exactly as it always has. A prior comes in one of two forms:

* ``hot_spots``: a mixture of round Gaussian hot spots (centre and sigma in metres, a
  weight each) plus a uniform share ``uniform_weight``. The weights are relative: each is
  divided by the sum of all of them and ``uniform_weight``. Each Gaussian is truncated to the
  area and renormalised, so a spot's normalised weight is exactly its share of the targets
  even near a wall.
* ``file``: a 2-D array of non-negative numbers (``.npy``, or ``.csv`` of numbers) laid over
  the area as a grid of equal cells: row 0 along the south wall, column 0 along the west wall,
  as the coverage cells ``coverage_r{row}_c{col}`` of the observation (so a CSV file reads
  upside down against a map). Any shape: each value is that cell's relative mass, spread
  evenly over it. In a config file the path is relative to that file (as ``base:`` is); a
  path given on the command line is relative to the working directory. Either way it is
  stored as an absolute path.

Either form is turned into the mass of each coverage cell of the world (``cell_masses``:
rows x cols, summing to 1, the grid of ``observation.coverage_cell_m``). A target is drawn
cell by cell from these masses, then uniformly inside its cell (``TargetSampler``); the
``prior`` observation group (``prior_features``) and the ``prior_lawnmower`` baseline read the
same masses, so what a drone is told is exactly the distribution it searches. Detail finer
than a coverage cell is averaged away: a smaller ``coverage_cell_m`` keeps more of it.
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import Field, field_validator, model_validator

from dronesearch.envs.strict import StrictModel

MAX_HOT_SPOTS = 64
MAX_FILE_CELLS = 1_000_000
"""Largest prior array read from a file (rows x columns)."""
FILE_SUFFIXES = (".npy", ".csv")


def _no_booleans(value: Any, what: str) -> Any:
    """Refuse YAML's ``true``/``false`` where a number is expected (pydantic reads 1 or 0)."""
    items = value if isinstance(value, list | tuple) else [value]
    if any(isinstance(v, bool) for v in items):
        raise ValueError(f"{what} is expected, not a boolean")
    return value


class HotSpot(StrictModel):
    """One Gaussian hot spot of the prior: ``{centre_m: [x, y], sigma_m: 5, weight: 1}``."""

    centre_m: tuple[float, float]
    """(east, north) of the spot's centre, metres; inside the area."""
    sigma_m: float = Field(gt=0.0, le=100_000.0, allow_inf_nan=False)
    """Standard deviation of the spot in each direction, metres."""
    weight: float = Field(1.0, gt=0.0, allow_inf_nan=False)
    """Relative weight: the spot's share of the targets is this over the sum of every spot's
    weight and ``uniform_weight``."""

    @field_validator("centre_m", mode="before")
    @classmethod
    def _a_pair(cls, value: Any) -> Any:
        pair = "a pair of numbers [east, north] in metres"
        if isinstance(value, list | tuple) and len(value) != 2:
            raise ValueError(f"{pair} is expected, got {len(value)} values")
        return _no_booleans(value, pair)

    @field_validator("centre_m")
    @classmethod
    def _finite(cls, value: tuple[float, float]) -> tuple[float, float]:
        if not all(math.isfinite(v) for v in value):
            raise ValueError("each coordinate must be a finite number of metres")
        return value

    @field_validator("sigma_m", "weight", mode="before")
    @classmethod
    def _a_number(cls, value: Any) -> Any:
        return _no_booleans(value, "a number")


class TargetsPriorConfig(StrictModel):
    """Where targets are likely (beyond the paper): Gaussian hot spots, or a file of masses.

    Give ``hot_spots`` (with a ``uniform_weight``) or a ``file``; see ``envs.prior``.
    """

    hot_spots: list[HotSpot] = Field(default_factory=list, max_length=MAX_HOT_SPOTS)
    """Gaussian hot spots, e.g. ``[{centre_m: [15, 30], sigma_m: 4, weight: 0.4}]``; each
    truncated to the area."""
    uniform_weight: float = Field(0.0, ge=0.0, allow_inf_nan=False)
    """With ``hot_spots``: relative weight of a uniform share over the whole area (0: none)."""
    file: str | None = None
    """Instead of ``hot_spots``: a ``.npy`` or ``.csv`` 2-D array of non-negative cell masses,
    row 0 along the south wall, column 0 along the west wall, any shape (relative to the
    config file that names it; stored absolute)."""

    @field_validator("uniform_weight", mode="before")
    @classmethod
    def _a_number(cls, value: Any) -> Any:
        return _no_booleans(value, "a number")

    @field_validator("file")
    @classmethod
    def _readable_array(cls, value: str | None) -> str | None:
        if value is None:
            return None
        path = Path(value).expanduser().resolve()
        load_prior_file(str(path))  # raises ValueError saying what is wrong with it
        return str(path)

    @model_validator(mode="after")
    def _one_form(self) -> TargetsPriorConfig:
        if bool(self.hot_spots) == (self.file is not None):
            given = "both" if self.hot_spots else "neither"
            raise ValueError(
                f"give either hot_spots (a list of {{centre_m, sigma_m, weight}}) or file (a "
                f".npy or .csv array of cell masses), got {given}"
            )
        if self.file is not None and self.uniform_weight:
            raise ValueError(
                f"uniform_weight = {self.uniform_weight} goes with hot_spots; a file's array "
                "holds its own uniform share (add a constant to it)"
            )
        return self


def load_prior_file(path: str) -> np.ndarray:
    """The float64 (rows, cols) array of a prior file, checked; raises ``ValueError``.

    Cached on the file's path, size and modification time (configs are validated often).
    """
    p = Path(path)
    if p.suffix.lower() not in FILE_SUFFIXES:
        raise ValueError(f"a .npy or .csv file is expected, got a {p.suffix or 'suffix-less'} file")
    try:
        stat = p.stat()
    except OSError:
        raise ValueError(f"no such file (looked for {p})") from None
    if not p.is_file():
        raise ValueError(f"{p} is not a file")
    return _load(str(p), stat.st_size, stat.st_mtime_ns).copy()


@lru_cache(maxsize=16)
def _load(path: str, size: int, mtime_ns: int) -> np.ndarray:
    """``load_prior_file`` past its path checks; the size and time key the cache."""
    try:
        if path.lower().endswith(".npy"):
            raw = np.load(path, allow_pickle=False)
        else:
            raw = np.loadtxt(path, delimiter=",", ndmin=2, dtype=np.float64)
        array = np.asarray(raw, dtype=np.float64)
    except (OSError, ValueError, TypeError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ValueError(f"cannot read it as an array of numbers: {first}") from None
    if array.ndim != 2 or 0 in array.shape:
        raise ValueError(
            "a 2-D array of cell masses (rows south to north, columns west to east) is "
            f"expected, got shape {array.shape}"
        )
    if array.size > MAX_FILE_CELLS:
        raise ValueError(f"at most {MAX_FILE_CELLS:,} cells, got shape {array.shape}")
    for bad, rule in ((~np.isfinite(array), "finite"), (array < 0, ">= 0")):
        if bad.any():
            r, c = np.argwhere(bad)[0]
            raise ValueError(f"every mass must be {rule}, got {array[r, c]} at row {r}, column {c}")
    if array.sum() <= 0:
        raise ValueError("the masses must have a positive sum (every one is 0)")
    array.setflags(write=False)
    return array


def _phi(z: np.ndarray) -> np.ndarray:
    """The standard normal CDF, elementwise."""
    erf = np.vectorize(math.erf, otypes=[np.float64])
    return np.asarray(0.5 * (1.0 + erf(z / math.sqrt(2.0))))


def _truncated_axis(centre: float, sigma: float, side: float, n: int) -> np.ndarray:
    """Mass of each of ``n`` equal cells over [0, side] of a normal truncated to [0, side]."""
    cdf = _phi((np.linspace(0.0, side, n + 1) - centre) / sigma)
    return np.diff(cdf) / (cdf[-1] - cdf[0])  # a centre inside the area keeps this >= ~0.5


def _resample_axis(a: np.ndarray, n_out: int, axis: int) -> np.ndarray:
    """Masses of ``n_out`` equal cells along ``axis`` from those of ``a``'s cells.

    Each of ``a``'s masses is spread evenly over its cell: the cumulative mass, interpolated
    at the new edges.
    """
    a = np.moveaxis(a, axis, -1)
    n_in = a.shape[-1]
    if n_in == n_out:
        return np.moveaxis(a, -1, axis)
    cum = np.concatenate([np.zeros((*a.shape[:-1], 1)), np.cumsum(a, axis=-1)], axis=-1)
    edges = np.linspace(0.0, n_in, n_out + 1)
    i = np.minimum(np.floor(edges).astype(np.int64), n_in - 1)
    at_edges = cum[..., i] + (edges - i) * a[..., i]
    return np.moveaxis(np.diff(at_edges, axis=-1), -1, axis)


def cell_masses(
    prior: TargetsPriorConfig | None, width_m: float, height_m: float, rows: int, cols: int
) -> np.ndarray:
    """(rows, cols) float64 share of the targets in each cell of the grid over the area.

    Row 0 is along the south wall, column 0 along the west wall; the shares sum to 1.
    ``None`` (no prior) is uniform.
    """
    if prior is None:
        return np.full((rows, cols), 1.0 / (rows * cols))
    if prior.file is not None:
        array = load_prior_file(prior.file)
        masses = _resample_axis(_resample_axis(array, rows, 0), cols, 1)
    else:
        masses = np.full((rows, cols), prior.uniform_weight / (rows * cols))
        for spot in prior.hot_spots:
            (x, y), s = spot.centre_m, spot.sigma_m
            py = _truncated_axis(y, s, height_m, rows)
            px = _truncated_axis(x, s, width_m, cols)
            masses += spot.weight * np.outer(py, px)
    masses = np.maximum(masses, 0.0)  # interpolation rounding
    return np.asarray(masses / masses.sum())


def hot_spot_cells(
    centres: np.ndarray,
    sigmas: np.ndarray,
    weights: np.ndarray,
    uniform: np.ndarray,
    area_m: tuple[float, float],
    grid: tuple[int, int],
) -> np.ndarray:
    """(M, rows, cols) cell masses of M hot-spot priors at once, each summing to 1.

    :param centres: (M, K, 2) spot centres (east, north), metres, inside the area.
    :param sigmas: (M, K) spot sigmas, metres.
    :param weights: (M, K) each spot's share of the targets (0 for an unused spot).
    :param uniform: (M,) the uniform share (each world's weights and this sum to 1).

    The masses ``cell_masses`` gives for the same spots (each Gaussian truncated to the area
    and renormalised), batched over worlds for the per-episode draws (``envs.draws``).
    """
    from scipy.special import ndtr  # the normal CDF, vectorized

    (width, height), (rows, cols) = area_m, grid

    def axis(centre: np.ndarray, side: float, n: int) -> np.ndarray:
        edges = np.linspace(0.0, side, n + 1)
        cdf = ndtr((edges - centre[..., None]) / sigmas[..., None])  # (M, K, n + 1)
        return np.asarray(np.diff(cdf, axis=-1) / (cdf[..., -1:] - cdf[..., :1]))

    py, px = axis(centres[..., 1], height, rows), axis(centres[..., 0], width, cols)
    masses = np.einsum("mk,mkr,mkc->mrc", weights, py, px)
    masses += (np.asarray(uniform) / (rows * cols))[:, None, None]
    masses = np.maximum(masses, 0.0)
    return np.asarray(masses / masses.sum(axis=(1, 2), keepdims=True))


def sample_cells(
    rng: np.random.Generator, masses: np.ndarray, n: int, area_m: tuple[float, float], cols: int
) -> np.ndarray:
    """(M, n, 2) positions drawn from each of M worlds' cell masses (M, cells), row-major.

    ``TargetSampler``'s rule (a cell by its mass, then a uniform point in it) with a prior per
    world: one draw of (M, n, 3) uniforms from ``rng``.
    """
    m, n_cells = masses.shape
    rows = n_cells // cols
    size = np.asarray(area_m)
    cell_m = size / np.array([cols, rows])
    cdf = np.cumsum(masses, axis=1)
    u = rng.random((m, n, 3))
    cell = np.count_nonzero(cdf[:, None, :] <= (u[..., 0] * cdf[:, -1:])[..., None], axis=-1)
    cell = np.minimum(cell, n_cells - 1)
    corner = np.stack([cell % cols, cell // cols], axis=-1) * cell_m
    return np.asarray(np.minimum(corner + u[..., 1:] * cell_m, size))


class TargetSampler:
    """Draws target positions from cell masses: a cell by its mass, then a uniform point in it.

    One draw of ``(..., 3)`` uniforms per call, from the generator given (the world's layout
    stream), so a seed gives the same layouts on every run.
    """

    def __init__(self, masses: np.ndarray, width_m: float, height_m: float) -> None:
        self.rows, self.cols = masses.shape
        self.cdf = np.cumsum(masses.ravel())
        self.cell = np.array([width_m / self.cols, height_m / self.rows])
        self.size = np.array([width_m, height_m])

    def __call__(self, rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
        """(*shape, 2) target positions (east, north), metres, inside the area."""
        u = rng.random((*shape, 3))
        cell = np.searchsorted(self.cdf, u[..., 0] * self.cdf[-1], side="right")
        cell = np.minimum(cell, self.cdf.size - 1)
        corner = np.stack([cell % self.cols, cell // self.cols], axis=-1) * self.cell
        return np.asarray(np.minimum(corner + u[..., 1:] * self.cell, self.size))


PRIOR_FEATURES: tuple[tuple[str, float, float], ...] = (
    ("prior_north", 0.0, 1.0),
    ("prior_east", 0.0, 1.0),
    ("prior_south", 0.0, 1.0),
    ("prior_west", 0.0, 1.0),
    ("prior_unswept", 0.0, 1.0),
)
"""The ``prior`` group: where the prior mass of a drone's own unswept cells lies, and how much."""


def prior_features(
    masses: np.ndarray, centres: np.ndarray, coverage: np.ndarray, pos: np.ndarray
) -> np.ndarray:
    """The ``prior`` features (M, N, 5), float32.

    :param masses: (cells,) the prior mass of each coverage cell (``cell_masses``, flattened),
        or (M, 1, cells) each world's own (drawn priors, ``envs.draws``).
    :param centres: (cells, 2) the cells' centres, metres.
    :param coverage: (M, N, cells) each drone's own swept cells.
    :param pos: (M, N, 2) drone positions, metres.

    The cells a drone has not swept are split into four quarter-planes around it by the
    direction of their centres (north: more north than east or west of it, likewise south;
    the rest east or west, a tie going east); the first four values are each quarter's
    share of the drone's unswept mass (0 when none is left), the fifth that mass itself.
    """
    left = np.where(coverage, np.float32(0), masses.astype(np.float32))  # (M, N, cells)
    dx = centres[:, 0] - pos[..., 0:1]
    dy = centres[:, 1] - pos[..., 1:2]
    ax = np.abs(dx)
    north, south = dy > ax, -dy > ax
    east = ~north & ~south & (dx >= 0)
    west = ~north & ~south & ~east
    total = left.sum(axis=2)
    inv = np.where(total > 0, 1 / np.maximum(total, np.float32(1e-30)), np.float32(0))
    out = np.empty((*pos.shape[:2], len(PRIOR_FEATURES)), dtype=np.float32)
    for k, quarter in enumerate((north, east, south, west)):
        np.minimum((left * quarter).sum(axis=2) * inv, 1, out=out[..., k])
    np.minimum(total, 1, out=out[..., 4])
    return out
