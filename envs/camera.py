"""The camera footprint: the sector test, and the cells of the coverage grid it sweeps.

A drone's camera sees a circular sector centred on its yaw (``fov_deg`` wide, ``range_m``
deep). ``Sector.contains`` is the one test used both for target detection and for the coverage
memory. ``CoverageStencil`` finds the coverage cells whose probe point (the centre, or an edge
cell's point on the wall with ``observation.coverage_probe: wall``) lies in a sector by testing
only the few cells near each drone (a precomputed window of cell offsets) instead of all
rows x cols cells.
"""

from __future__ import annotations

import math

import numpy as np

from dronesearch.envs.config import WorldConfig

EDGE_SLACK = 1e-5
"""Relative slack of the sector test, so that a point exactly on the sector's edge (at the
range or at fov/2) counts as inside despite float32 rounding: 0.1 mm at 10 m."""


class Sector:
    """The camera's footprint: a circular sector ``fov_deg`` wide and ``range_m`` deep.

    The exact sector test (the authors' simulator tested the bounding box): distance at most
    ``range_m`` and angle to the yaw at most ``fov_deg / 2``, written without arctan as
    ``along >= dist * cos(fov / 2)`` so that it holds for any field of view up to 360
    degrees. Points on the edges count as inside.
    """

    def __init__(self, cfg: WorldConfig) -> None:
        cam = cfg.camera
        self.range_in = np.float32(cam.range_m * (1 + EDGE_SLACK))
        self.cos_in = np.float32(math.cos(math.radians(cam.fov_deg) / 2) - EDGE_SLACK)

    def contains(
        self, dx: np.ndarray, dy: np.ndarray, yaw_cos: np.ndarray, yaw_sin: np.ndarray
    ) -> np.ndarray:
        """Whether offsets (dx, dy) from the camera lie in the sector.

        The yaw's cos and sin broadcast against ``dx``.
        """
        dist = np.sqrt(dx * dx + dy * dy)
        along = dx * yaw_cos
        along += dy * yaw_sin
        inside = dist <= self.range_in
        dist *= self.cos_in
        inside &= along >= dist
        return inside


def cell_centres(cfg: WorldConfig) -> np.ndarray:
    """(rows * cols, 2) centres of the coverage grid, row-major from the south-west corner."""
    rows, cols = cfg.grid_shape
    cw, ch = cfg.area_width_m / cols, cfg.area_height_m / rows
    gx, gy = np.meshgrid((np.arange(cols) + 0.5) * cw, (np.arange(rows) + 0.5) * ch)
    return np.stack([gx.ravel(), gy.ravel()], axis=1).astype(np.float32)


def probe_axis(
    index: np.ndarray, n: int, side_m: float, wall: bool, inset_m: float = 0.0
) -> np.ndarray:
    """float32 probe coordinate along one axis of the cells ``index`` (of ``n`` over ``side_m``).

    The cell's centre, or with ``wall`` a point ``inset_m`` inside the wall for the first and
    last cell (a single cell keeps its centre: it touches both walls).
    """
    cell = np.float32(side_m / n)
    probe = (index + 0.5).astype(np.float32) * cell
    if wall and n > 1:
        probe = np.where(index == 0, np.float32(inset_m), probe)
        probe = np.where(index == n - 1, np.float32(side_m - inset_m), probe)
    return probe.astype(np.float32)


def _probe_args(cfg: WorldConfig) -> tuple[bool, float]:
    """(wall probes on, their inset) from ``cfg.observation``."""
    return cfg.observation.coverage_probe == "wall", cfg.observation.coverage_wall_inset_m


def cell_probes(cfg: WorldConfig) -> np.ndarray:
    """(rows * cols, 2) the points the camera must see to sweep each cell, row-major.

    ``observation.coverage_probe``: the centres, or with ``wall`` the edge cells' points on the
    wall (``coverage_wall_inset_m`` inside it); the same float32 coordinates
    ``CoverageStencil`` tests.
    """
    wall, inset = _probe_args(cfg)
    rows, cols = cfg.grid_shape
    px = probe_axis(np.arange(cols), cols, cfg.area_width_m, wall, inset)
    py = probe_axis(np.arange(rows), rows, cfg.area_height_m, wall, inset)
    gx, gy = np.meshgrid(px, py)
    return np.stack([gx.ravel(), gy.ravel()], axis=1)


class CoverageStencil:
    """The coverage cells a camera sweeps, testing only a window of cells around each drone.

    A cell is swept when its probe point (``cell_probes``: its centre, or for an edge cell
    with ``coverage_probe: wall`` its point on the wall, or ``coverage_wall_inset_m`` inside
    it) lies in the sector (``Sector``). Any
    probe within ``range_m`` of a drone in cell (r0, c0) is in rows r0 + dr, columns c0 + dc
    for offsets in a fixed window, so only those (about 25 for the defaults, against 108
    cells) are tested.
    """

    def __init__(self, cfg: WorldConfig) -> None:
        self.sector = Sector(cfg)
        self.rows, self.cols = cfg.grid_shape
        self.n_cells = self.rows * self.cols
        self.cell_w = cfg.area_width_m / self.cols
        self.cell_h = cfg.area_height_m / self.rows
        reach = cfg.camera.range_m * (1 + 1e-3)  # a little extra: the window is a superset

        def offsets(cell: float) -> np.ndarray:
            # Centre (c0 + d + 0.5) * cell is within reach of x in [c0 * cell, (c0 + 1) * cell)
            # only for d in [-(reach / cell + 0.5), reach / cell + 0.5].
            k = math.floor(reach / cell + 0.5)
            return np.arange(-k, k + 1)

        dr, dc = np.meshgrid(offsets(self.cell_h), offsets(self.cell_w), indexing="ij")
        self.d_row, self.d_col = dr.ravel(), dc.ravel()
        # Probe coordinates of every row and column the window can reach, looked up by index
        # + pad (a wall probe lies within reach of a drone in its cell too: the window holds).
        wall, inset = _probe_args(cfg)
        self.pad_r, self.pad_c = int(-dr.min()) + 1, int(-dc.min()) + 1
        rows_i = np.arange(-self.pad_r, self.rows + self.pad_r + 1)
        cols_i = np.arange(-self.pad_c, self.cols + self.pad_c + 1)
        self.probe_y = probe_axis(rows_i, self.rows, cfg.area_height_m, wall, inset)
        self.probe_x = probe_axis(cols_i, self.cols, cfg.area_width_m, wall, inset)

    def swept(
        self, pos: np.ndarray, yaw_cs: np.ndarray, looking: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(world, drone, cell) indices of every cell in the sector of a looking drone.

        :param pos: (M, N, 2) drone positions.
        :param yaw_cs: (2, M, N) cos and sin of the yaws.
        :param looking: (M, N) the camera is on.
        """
        x, y = pos[..., 0:1], pos[..., 1:2]
        row = np.floor(y / np.float32(self.cell_h)).astype(np.int64) + self.d_row  # (M, N, S)
        col = np.floor(x / np.float32(self.cell_w)).astype(np.int64) + self.d_col
        dx = self.probe_x[np.clip(col + self.pad_c, 0, len(self.probe_x) - 1)] - x
        dy = self.probe_y[np.clip(row + self.pad_r, 0, len(self.probe_y) - 1)] - y
        hit = self.sector.contains(dx, dy, yaw_cs[0][..., None], yaw_cs[1][..., None])
        hit &= (row >= 0) & (row < self.rows) & (col >= 0) & (col < self.cols)
        hit &= looking[..., None]
        world, drone, k = np.nonzero(hit)
        return world, drone, row[world, drone, k] * self.cols + col[world, drone, k]
