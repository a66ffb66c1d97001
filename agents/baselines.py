"""Scripted policies to compare the learned team with (the paper's section VI, Fig. 6).

Each baseline is a ``DronePolicy``: ``(obs (B, D), episode_start (B,)) -> actions (B,)`` for
one drone in B worlds, the same interface as ``envs.vec_env.TeammatePolicy``, so a baseline
can also be a fixed teammate of learners in training. They read the ``paper`` observation
features only (by name, through ``envs.observation.feature_index``).

* ``random``: uniform over the six actions (the paper's random policy).
* ``wall_avoiding``: the paper's "collision-free" policy: random, except that when the
  nearest wall is closer than ``wall_margin_m`` the drone takes the move pointing away from
  that wall. The authors' simulator mapped two of the four walls to the wrong action; this
  one is right for all four. With the original's 1 m margin it still crashes (about 1.1
  times per episode in the paper's world): speed noise carries a drone past a 1 m margin in
  one 1 m step.
* ``wall_avoiding_safe``: the same policy with the margin computed from the world config
  (``safe_wall_margin_m``): collision-free under the configured noise.
* ``lawnmower``: a scripted, coordinated boustrophedon (not in the paper). The area is split
  into one band per drone along its long side; each band is flown in back-and-forth passes
  with the camera turned perpendicular to the motion. It knows its drone index and the team
  size, which learners do not: it is the near-optimal reference. Its former name ``sweep`` is
  still read (``current_name``).
* ``prior_lawnmower``: the lawnmower flying its passes heaviest first by the target prior
  (``world.targets_prior``; ``LawnmowerPolicy``'s ``prior_order``), where that finds sooner.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping
from typing import Literal, TypeVar, get_args

import numpy as np
from pydantic import BeforeValidator

from dronesearch.agents.config import BaselinesConfig
from dronesearch.agents.prior_order import Pass, band_geometry, order_passes
from dronesearch.agents.team import DronePolicy, ScriptedTeam
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import N_ACTIONS
from dronesearch.envs.observation import feature_index

BaselineName = Literal[
    "random", "wall_avoiding", "wall_avoiding_safe", "lawnmower", "prior_lawnmower"
]
"""The baselines' names: the one list (configs, ``make_baseline`` and the commands use it)."""

BASELINES: tuple[BaselineName, ...] = get_args(BaselineName)
"""Names accepted by ``make_baseline``, in order."""

RENAMED: dict[str, BaselineName] = {"sweep": "lawnmower"}
"""Former baseline names -> current names: still accepted on input and read in old output files."""

_NOTED: set[str] = set()
"""Former names already noted on stderr by this process (``current_name``)."""

V = TypeVar("V")


def current_name(name: object) -> object:
    """The current name for a former baseline name, noted once per process on stderr.

    Any other value comes back unchanged (to be checked by the caller, or by the field's type:
    ``AcceptsFormerNames`` runs this before a field's own validation).
    """
    if not isinstance(name, str) or name not in RENAMED:
        return name
    new = RENAMED[name]
    if name not in _NOTED:
        _NOTED.add(name)
        print(f"note: policy {name!r} is now called {new!r}", file=sys.stderr)
    return new


AcceptsFormerNames = BeforeValidator(current_name)
"""Field metadata: a baseline's former name is read as its current one (with the one-line note)."""


def with_current_keys(data: Mapping[str, V]) -> dict[str, V]:
    """``data`` keyed by the current baseline names (an old output file's ``sweep`` entry).

    Silent: the file is ours, not the user's input. A key present under both names keeps the
    entry under the current name.
    """
    out: dict[str, V] = {}
    for key, value in data.items():
        new = RENAMED.get(key, key)
        if new not in out or new == key:
            out[new] = value
    return out


NORTH, EAST, SOUTH, WEST, YAW_LEFT, YAW_RIGHT = range(N_ACTIONS)


def _rng(*keys: int) -> np.random.Generator:
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(list(keys))))


def _index(world: WorldConfig, name: str) -> int:
    try:
        return feature_index(world, name)
    except KeyError:
        raise ValueError(
            f"the baselines read the 'paper' observation features, but the config has "
            f"features {world.observation.features}; add 'paper' to world.observation.features"
        ) from None


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2 * np.pi) - np.pi


class RandomPolicy:
    """Uniform over the six actions, from its own seeded generator."""

    def __init__(self, world: WorldConfig, seed: int, drone: int) -> None:
        _index(world, "x")  # the same features requirement as the other baselines
        self.seed, self.drone = seed, drone
        self.rng = _rng(seed, drone)

    def reseed(self, key: int) -> None:
        """Restart the generator from (seed, drone, key)."""
        self.rng = _rng(self.seed, self.drone, key)

    def __call__(self, obs: np.ndarray, episode_start: np.ndarray) -> np.ndarray:
        """One uniform action per world."""
        return np.asarray(self.rng.integers(0, N_ACTIONS, size=obs.shape[0]))


class WallAvoidingPolicy(RandomPolicy):
    """Random, but within ``margin_m`` of its nearest wall the drone moves away from it."""

    # (feature, the move pointing away from that wall)
    WALLS = (("wall_west", EAST), ("wall_east", WEST), ("wall_south", NORTH), ("wall_north", SOUTH))

    def __init__(self, world: WorldConfig, margin_m: float, seed: int, drone: int) -> None:
        super().__init__(world, seed, drone)
        self.margin_m = margin_m
        self.cap_m = world.observation.wall_distance_cap_m
        self.cols = [_index(world, name) for name, _ in self.WALLS]
        self.away = np.array([a for _, a in self.WALLS])

    def __call__(self, obs: np.ndarray, episode_start: np.ndarray) -> np.ndarray:
        """Random actions, overridden by the away-move where the nearest wall is too close."""
        actions = super().__call__(obs, episode_start)
        dist = obs[:, self.cols].astype(np.float64) * self.cap_m  # metres, capped
        nearest = np.argmin(dist, axis=1)
        # A tiny tolerance absorbs the float32 rounding of the observation.
        close = dist[np.arange(obs.shape[0]), nearest] < self.margin_m + 1e-4
        return np.where(close, self.away[nearest], actions)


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
    uniform prior the plan is the lawnmower's, step for step.

    State: the waypoint index of each world, reset where ``episode_start`` is True.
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
        self.cols = {n: _index(world, n) for n in ("x", "y", "yaw_cos", "yaw_sin")}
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
        ends = (self.margin, self.u_len - self.margin)
        if prior_order:
            order = order_passes(band_geometry(world, drone, ends), passes)
            passes = [passes[j] for j in order]
        self.band = (lo, lo + band)
        self.passes = passes
        lines = self.lines = [(p.line, p.facing) for p in passes]
        # A pass cannot see the corner between its line and the end wall on its looking
        # side (the sector's edge is fov/2 off the perpendicular). At each pass end (and at
        # the first pass start) the camera turns toward the end wall just enough for its
        # sector to meet the wall direction, then back: a few hover steps per pass.
        half = cam.fov_deg / 2
        look = math.radians(90.0 - min(half, 90.0 - half)) if params.sweep_corner_looks else 0.0
        plan: list[tuple[float, float, float]] = []  # (u, v, yaw)
        for j, (v, facing) in enumerate(lines):
            start, end = (ends[0], ends[1]) if j % 2 == 0 else (ends[1], ends[0])
            yaw = self._facing_yaw(facing)
            if look and j == 0:
                plan.append((start, v, self._toward_wall(yaw, start > end, look)))
            plan += [(start, v, yaw), (end, v, yaw)]
            if look:
                plan.append((end, v, self._toward_wall(yaw, end > start, look)))
        self.plan_uv = plan
        self._wu = np.array([p[0] for p in plan])
        self._wv = np.array([p[1] for p in plan])
        self._wyaw = np.array([p[2] for p in plan])
        # Sense of each large turn (> 90 degrees) fixed in advance, through the direction of the
        # nearest end wall so the camera sweeps the corner; 0 = shortest way.
        start_yaw = {"corner": math.atan2(world.area_height_m, world.area_width_m)}
        prev = [start_yaw.get(world.start, math.pi / 2 if world.start == "edge" else 0.0)]
        prev += [p[2] for p in plan[:-1]]
        self._sense = np.array(
            [self._turn_sense(a, p[2], p[0]) for a, p in zip(prev, plan, strict=True)]
        )
        self.leg: np.ndarray = np.zeros(0, dtype=np.int64)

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
        self.leg[np.asarray(episode_start, dtype=bool)] = 0
        x = obs[:, self.cols["x"]].astype(np.float64) * self.w
        y = obs[:, self.cols["y"]].astype(np.float64) * self.h
        yaw = np.arctan2(obs[:, self.cols["yaw_sin"]], obs[:, self.cols["yaw_cos"]]).astype(
            np.float64
        )
        u, v = (y, x) if self.transposed else (x, y)
        n_legs = len(self.plan_uv)
        for _ in range(n_legs):  # skip every waypoint already reached (at most a full round)
            du, dv = self._wu[self.leg] - u, self._wv[self.leg] - v
            err = _wrap(self._wyaw[self.leg] - yaw)
            reached = (
                (np.abs(du) <= self.tol_u)
                & (np.abs(dv) <= self.tol_v)
                & (np.abs(err) <= self.yaw_tol)
            )
            if not reached.any():
                break
            self.leg = np.where(reached, (self.leg + 1) % n_legs, self.leg)
        du, dv = self._wu[self.leg] - u, self._wv[self.leg] - v
        err = _wrap(self._wyaw[self.leg] - yaw)
        # A large turn keeps the sense planned for it (through the nearest end wall).
        planned = self._sense[self.leg]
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


def safe_wall_margin_m(world: WorldConfig, sigmas: float) -> float:
    """The ``wall_avoiding_safe`` margin: no move from this far out can cross a wall.

    A move covers ``max(speed + e, 0) x dt`` metres with speed noise ``e ~ N(0, speed_std)``,
    in a direction perturbed by the heading noise; its component toward any wall is at most
    its length (heading noise only turns a step away from the wall's normal, shortening it).
    So a random move from at least ``dt x (speed + sigmas x speed_std)`` from every wall
    crashes only if the speed noise exceeds ``sigmas`` standard deviations, and the away-move
    taken closer in leaves the nearest wall (as long as the heading noise stays below 90
    degrees). The paper's world (1 m/s, std 0.1 m/s, 1 s steps) with the default 6 sigmas
    gives 1.6 m; without speed noise it is one step, the original's 1 m.
    """
    return world.dt_s * (world.speed_mps + sigmas * world.noise.speed_std_mps)


def make_baseline(
    name: str, world: WorldConfig, params: BaselinesConfig, drone: int, seed: int
) -> DronePolicy:
    """Build baseline ``name`` for drone ``drone`` of the team described by ``world``.

    A former name (``RENAMED``) builds the current baseline.
    """
    name = str(current_name(name))
    policy: RandomPolicy | LawnmowerPolicy
    if name == "random":
        policy = RandomPolicy(world, seed, drone)
    elif name == "wall_avoiding":
        policy = WallAvoidingPolicy(world, params.wall_margin_m, seed, drone)
    elif name == "wall_avoiding_safe":
        margin = safe_wall_margin_m(world, params.safe_wall_sigmas)
        cap = world.observation.wall_distance_cap_m
        if margin >= cap:
            raise ValueError(
                f"wall_avoiding_safe needs a margin of {margin:.3g} m, but the observation caps "
                f"wall distances at {cap:.3g} m; raise world.observation.wall_distance_cap_m"
            )
        policy = WallAvoidingPolicy(world, margin, seed, drone)
    elif name in ("lawnmower", "prior_lawnmower"):
        policy = LawnmowerPolicy(world, params, drone, world.n_drones, name == "prior_lawnmower")
    else:
        raise ValueError(f"unknown baseline {name!r}; expected one of {', '.join(BASELINES)}")
    return policy


def baseline_team(
    name: str, world: WorldConfig, params: BaselinesConfig, seed: int
) -> ScriptedTeam:
    """A team of ``world.n_drones`` drones all running baseline ``name``."""
    return ScriptedTeam(
        [make_baseline(name, world, params, i, seed) for i in range(world.n_drones)]
    )


def make_teammates(
    names: Mapping[int, str], world: WorldConfig, params: BaselinesConfig, seed: int
) -> dict[int, DronePolicy]:
    """Fixed baseline teammates by drone index (``train.teammates`` of a config)."""
    return {d: make_baseline(name, world, params, d, seed) for d, name in sorted(names.items())}
