"""The scripted lawnmower baselines, ``lawnmower`` and ``prior_lawnmower`` (``agents.baselines``).

A coordinated boustrophedon: one band per drone along the long side of the area, each flown
in back-and-forth passes with the camera perpendicular to the motion (``LawnmowerPolicy``).
The ``prior_lawnmower`` flies its passes heaviest first by the target prior
(``agents.prior_order``). With ``world.episode_draws.targets_prior`` every world has its own
prior each episode: bound to the world (``bind_world``, done by ``agents.rollout`` and by the
training loop's teammates), the prior lawnmower replans each world at each of its episode
starts from that world's prior; unbound, it plans once from ``world.targets_prior`` (uniform
when the prior is drawn: the lawnmower's plan).

Also what every baseline shares: the action numbers and the check that the ``paper``
observation features, which the baselines read by name, are observed (``paper_index``).
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import numpy as np

from dronesearch.agents.config import BaselinesConfig
from dronesearch.agents.prior_order import Pass, band_geometry, order_passes
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import N_ACTIONS
from dronesearch.envs.observation import feature_index

NORTH, EAST, SOUTH, WEST, YAW_LEFT, YAW_RIGHT = range(N_ACTIONS)


class PriorWorld(Protocol):
    """What a bound prior lawnmower reads of the world (``envs.core.BatchedSearchWorld``)."""

    @property
    def prior_cells(self) -> np.ndarray | None:
        """(B, cells) each world's drawn prior, or None when the prior is not drawn."""

    def target_prior(self, idx: np.ndarray) -> np.ndarray:
        """(M, rows, cols) the current target prior of the worlds ``idx``."""
        ...


def paper_index(world: WorldConfig, name: str) -> int:
    """Index of a ``paper`` feature, or ``ValueError`` saying the baselines need them."""
    try:
        return feature_index(world, name)
    except KeyError:
        raise ValueError(
            f"the baselines read the 'paper' observation features, but the config has "
            f"features {world.observation.features}; add 'paper' to world.observation.features"
        ) from None


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2 * np.pi) - np.pi


class LawnmowerPolicy:
    """Coordinated lawnmower over one band per drone, camera perpendicular to the passes.

    Geometry (derived from the camera, not tuned per config): the bands run along the long
    side of the area; band ``i`` of ``N`` spans ``[i, i+1] * V / N`` across it. With the
    camera turned perpendicular to the motion a pass sees a strip ``range_m`` wide on one
    side of the drone (the camera's 60 degree sector contains the perpendicular as long as the
    yaw is within ``fov/2`` of it, so yaw drift up to the tolerance costs no width). Lateral
    drift of up to ``tol`` on each side leaves ``range_m - 2 tol`` of guaranteed width, which
    fixes the number of passes per band, ``ceil(band / width)``, spread evenly over the band.
    Each pass looks to the +v side (north for east-west bands), so no 180 degree turn is
    needed between passes; only a pass whose line would lie outside the area (the band at the
    low wall) looks the other way. A yaw action is a hover step, so yaw corrections happen
    only when the drift exceeds the tolerance. When the plan is done and targets remain, the
    drone starts it again.

    ``prior_order`` (``prior_lawnmower``): each pass sweeps one strip of the band; the passes
    are flown heaviest strip first by the target prior where that finds a target sooner on
    average (``agents.prior_order``), so targets are found earlier where they are likelier. On a
    uniform prior the plan is the lawnmower's, step for step. Bound to a world whose prior is
    drawn per episode (``bind_world``), it orders the passes of each world afresh at each
    of its episode starts, from that world's prior (row ``b`` of the observations is world
    ``b``); the plans met so far are kept, one per order of the passes.

    State: the waypoint index of each world and the plan it flies, reset where
    ``episode_start`` is True.
    """

    def __init__(
        self,
        world: WorldConfig,
        params: BaselinesConfig,
        drone: int,
        n_drones: int,
        prior_order: bool = False,
    ) -> None:
        if not 0 <= drone < n_drones:
            raise ValueError(f"drone index {drone} out of range for a team of {n_drones}")
        self.cols = {n: paper_index(world, n) for n in ("x", "y", "yaw_cos", "yaw_sin")}
        self.w, self.h = world.area_width_m, world.area_height_m
        # Bands along the long side: u is the along-band axis, v the across-band axis.
        self.transposed = self.h > self.w
        self.u_len, self.v_len = (self.h, self.w) if self.transposed else (self.w, self.h)
        # In a geofenced world a waypoint nearer a wall than the fence cannot be reached.
        fence = world.geofence_m or 0.0
        self.margin = max(params.sweep_wall_margin_m, fence)
        self.tol_v = params.sweep_lateral_tolerance_m
        self.tol_u = 0.5 * world.speed_mps * world.dt_s
        cam = world.camera
        yaw_tol = params.sweep_yaw_tolerance_deg
        self.yaw_tol = math.radians(max(yaw_tol, 0.55 * world.yaw_step_deg))
        reach = cam.range_m
        width = max(reach - 2 * self.tol_v, 0.5)
        lo, band = drone * self.v_len / n_drones, self.v_len / n_drones
        n_pass = max(1, math.ceil(band / width - 1e-9))
        passes: list[Pass] = []
        for j in range(n_pass):
            centre = lo + (j + 0.5) * band / n_pass
            line, facing = centre - reach / 2, +1
            if line < self.margin:
                line, facing = centre + reach / 2, -1
            line = min(max(line, self.margin), self.v_len - self.margin)
            strip = (lo + j * band / n_pass, lo + (j + 1) * band / n_pass)
            passes.append(Pass(line, facing, strip))
        passes.sort(key=lambda p: (p.line, p.facing))
        ends = self.ends = (self.margin, self.u_len - self.margin)
        self.world, self.drone, self.own_passes = world, drone, passes
        self.prior_order = prior_order
        order = list(range(len(passes)))
        if prior_order:
            order = order_passes(band_geometry(world, drone, ends), passes)
            passes = [passes[j] for j in order]
        self.band = (lo, lo + band)
        self.passes = passes
        self.lines = [(p.line, p.facing) for p in passes]
        # A pass cannot see the corner between its line and the end wall on its looking
        # side (the sector's edge is fov/2 off the perpendicular). At each pass end (and at
        # the first pass start) the camera turns toward the end wall just enough for its
        # sector to meet the wall direction, then back: a few hover steps per pass.
        half = cam.fov_deg / 2
        self.look = (
            math.radians(90.0 - min(half, 90.0 - half)) if params.sweep_corner_looks else 0.0
        )
        start_yaw = {"corner": math.atan2(world.area_height_m, world.area_width_m)}
        self.start_yaw = start_yaw.get(world.start, math.pi / 2 if world.start == "edge" else 0.0)
        self.plan_uv = self._plan(passes)
        self.plans = self._plan_table(self.plan_uv)[None]
        """(plans, 4, waypoints): u, v, yaw and planned turn sense of each plan's waypoints;
        plan 0 is the one above (``plan_uv``), the others per-world replans."""
        self.plan_of_order = {tuple(order): 0}
        self.plan_of: np.ndarray = np.zeros(0, dtype=np.int64)
        """(B,) the plan each world flies (0 unless replanned)."""
        self.source: PriorWorld | None = None
        self.leg: np.ndarray = np.zeros(0, dtype=np.int64)

    def _plan(self, passes: list[Pass]) -> list[tuple[float, float, float]]:
        """The waypoints (u, v, yaw) of flying ``passes`` in this order."""
        ends, look = self.ends, self.look
        plan: list[tuple[float, float, float]] = []  # (u, v, yaw)
        for j, (v, facing) in enumerate((p.line, p.facing) for p in passes):
            start, end = (ends[0], ends[1]) if j % 2 == 0 else (ends[1], ends[0])
            yaw = self._facing_yaw(facing)
            if look and j == 0:
                plan.append((start, v, self._toward_wall(yaw, start > end, look)))
            plan += [(start, v, yaw), (end, v, yaw)]
            if look:
                plan.append((end, v, self._toward_wall(yaw, end > start, look)))
        return plan

    def _plan_table(self, plan: list[tuple[float, float, float]]) -> np.ndarray:
        """(4, waypoints): u, v, yaw and the planned sense of each turn of ``plan``."""
        # Sense of each large turn (> 90 degrees) fixed in advance, through the direction of the
        # nearest end wall so the camera sweeps the corner; 0 = shortest way.
        prev = [self.start_yaw, *(p[2] for p in plan[:-1])]
        sense = [self._turn_sense(a, p[2], p[0]) for a, p in zip(prev, plan, strict=True)]
        return np.array([[p[0] for p in plan], [p[1] for p in plan], [p[2] for p in plan], sense])

    def bind_world(self, world: PriorWorld) -> None:
        """Read each world's current prior from ``world`` at its episode starts.

        Only a ``prior_lawnmower`` in a world whose prior is drawn per episode keeps it;
        otherwise its one plan is already that of every world.
        """
        drawn = self.prior_order and world.prior_cells is not None
        self.source = world if drawn else None

    def __getstate__(self) -> dict[str, Any]:
        """Pickled without the bound world (a checkpoint's teammates: bound again on load)."""
        return {**self.__dict__, "source": None}

    def _replan(self, worlds: np.ndarray) -> None:
        """Order the passes of the worlds ``worlds`` by their current priors."""
        assert self.source is not None
        masses = self.source.target_prior(worlds)
        for w, cells in zip(worlds, masses, strict=True):
            geo = band_geometry(self.world, self.drone, self.ends, cells)
            order = tuple(order_passes(geo, self.own_passes))
            if order not in self.plan_of_order:
                table = self._plan_table(self._plan([self.own_passes[j] for j in order]))
                self.plan_of_order[order] = len(self.plans)
                self.plans = np.concatenate([self.plans, table[None]])
            self.plan_of[w] = self.plan_of_order[order]

    def _turn_sense(self, yaw_from: float, yaw_to: float, u: float) -> float:
        two_pi = 2 * math.pi
        ccw = (yaw_to - yaw_from) % two_pi
        if min(ccw, two_pi - ccw) <= math.pi / 2:
            return 0.0
        via = self._u_yaw(+1 if u > self.u_len / 2 else -1)
        return 1.0 if (via - yaw_from) % two_pi < ccw else -1.0

    def _toward_wall(self, yaw: float, high_u_wall: bool, angle: float) -> float:
        """``yaw`` turned by ``angle`` toward the end wall at high u (or at low u)."""
        wall = self._u_yaw(+1 if high_u_wall else -1)
        sense = 1.0 if _wrap(np.array(wall - yaw)) > 0 else -1.0
        return float(_wrap(np.array(yaw + sense * angle)))

    def _facing_yaw(self, facing: int) -> float:
        """World yaw (radians from east, ccw) of looking to +v (facing 1) or -v (-1)."""
        if self.transposed:  # v is x: +v is east
            return 0.0 if facing > 0 else math.pi
        return math.pi / 2 if facing > 0 else -math.pi / 2

    @property
    def waypoints(self) -> list[tuple[float, float, float]]:
        """The plan in world coordinates: (x m, y m, camera yaw rad) per waypoint."""
        out = []
        for u, v, yaw in self.plan_uv:
            x, y = (v, u) if self.transposed else (u, v)
            out.append((x, y, float(yaw)))
        return out

    def __call__(self, obs: np.ndarray, episode_start: np.ndarray) -> np.ndarray:
        """One action per world, first rule that applies.

        Step back from a wall closer than 0.6 margins; else get back to the pass line if
        off it by more than the tolerance; else turn the camera if it is off by more than the
        tolerance; else move along the pass.
        Waypoints advance when reached.
        """
        b = obs.shape[0]
        if self.leg.shape != (b,):
            self.leg = np.zeros(b, dtype=np.int64)
            self.plan_of = np.zeros(b, dtype=np.int64)
        start = np.asarray(episode_start, dtype=bool)
        self.leg[start] = 0
        if self.source is not None and start.any():
            self._replan(np.flatnonzero(start))
        one = len(self.plans) == 1  # one plan for every world (always, unless replanned)
        wu, wv, wyaw, wsense = self.plans[0] if one else self.plans[self.plan_of].transpose(1, 0, 2)
        rows = np.arange(b)

        def at(table: np.ndarray) -> np.ndarray:
            """Each world's value of ``table`` (waypoints,) or (B, waypoints) at its leg."""
            return table[self.leg] if one else table[rows, self.leg]

        x = obs[:, self.cols["x"]].astype(np.float64) * self.w
        y = obs[:, self.cols["y"]].astype(np.float64) * self.h
        yaw = np.arctan2(obs[:, self.cols["yaw_sin"]], obs[:, self.cols["yaw_cos"]]).astype(
            np.float64
        )
        u, v = (y, x) if self.transposed else (x, y)
        n_legs = len(self.plan_uv)
        for _ in range(n_legs):  # skip every waypoint already reached (at most a full round)
            du, dv = at(wu) - u, at(wv) - v
            err = _wrap(at(wyaw) - yaw)
            reached = (
                (np.abs(du) <= self.tol_u)
                & (np.abs(dv) <= self.tol_v)
                & (np.abs(err) <= self.yaw_tol)
            )
            if not reached.any():
                break
            self.leg = np.where(reached, (self.leg + 1) % n_legs, self.leg)
        du, dv = at(wu) - u, at(wv) - v
        err = _wrap(at(wyaw) - yaw)
        # A large turn keeps the sense planned for it (through the nearest end wall).
        planned = at(wsense)
        sense = np.where((np.abs(err) > np.pi / 2) & (planned != 0), planned, np.sign(err))
        turn = np.where(sense >= 0, YAW_LEFT, YAW_RIGHT)
        move_v = np.where(dv > 0, self._move(+1, "v"), self._move(-1, "v"))
        move_u = np.where(du > 0, self._move(+1, "u"), self._move(-1, "u"))
        # Off the pass line: get back to it first (the camera does not matter while shifting
        # between lines); on it: fix the camera, then move along.
        off_line = np.abs(dv) > self.tol_v
        action = np.where(off_line, move_v, np.where(np.abs(err) > self.yaw_tol, turn, move_u))
        # Safety first: an overshoot or drift that brought the drone within 0.6 margins of a
        # wall is undone before any move along that wall (motion noise could push it out).
        walls = np.stack([u, self.u_len - u, v, self.v_len - v], axis=1)
        away = np.array([self._move(sign, ax) for ax in ("u", "v") for sign in (+1, -1)])
        nearest = np.argmin(walls, axis=1)
        too_close = walls[np.arange(b), nearest] < 0.6 * self.margin
        return np.where(too_close, away[nearest], action).astype(np.int64)

    def _u_yaw(self, sign: int) -> float:
        if self.transposed:  # u is y
            return math.pi / 2 if sign > 0 else -math.pi / 2
        return 0.0 if sign > 0 else math.pi

    def _move(self, sign: int, axis: str) -> int:
        """The move action along +/- u or v."""
        along_x = (axis == "u") != self.transposed
        if along_x:
            return EAST if sign > 0 else WEST
        return NORTH if sign > 0 else SOUTH
