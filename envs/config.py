"""Typed, strict configuration of the search world.

Every number the simulator uses is a field here, with its unit in its name. The defaults
are the paper's (Yehoshua et al., Table I and section III) or, where the paper is silent,
the authors' public simulator (see the docstring of each field). Unknown keys and
out-of-range values are rejected when the config is built.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from pydantic import Field, StrictInt, field_validator, model_validator

from dronesearch.envs.draws import (
    MAX_TARGET_SPEED_MPS,
    MAX_WIND_MPS,
    EpisodeDrawsConfig,
    refuse_fixed_and_drawn,
)
from dronesearch.envs.prior import TargetsPriorConfig, cell_masses
from dronesearch.envs.strict import StrictModel

MAX_COVERAGE_CELLS = 100_000
"""Every world keeps a coverage grid per drone; beyond this it outgrows memory and time."""

FeatureName = Literal[
    "paper", "time", "coverage", "frontier", "frontier_bearing", "stagnation", "wind", "prior"
]
CoverageProbe = Literal["centre", "wall"]
FrontierTarget = Literal["centre", "probe"]
StartPattern = Literal["corner", "random", "edge"]
TargetMotionModel = Literal["static", "random_walk", "bounce"]


class NoiseConfig(StrictModel):
    """Zero-mean Gaussian perturbations applied after every action (paper, section III-C)."""

    direction_std_rad: float = Field(0.1, ge=0.0)
    """Std of the direction of motion, radians. The paper says 0.1 with no unit; the
    original simulator used degrees (negligible). Radians make the perturbation felt."""
    speed_std_mps: float = Field(0.1, ge=0.0)
    """Std of the speed of a move, m/s (nominal speed 1 m/s)."""
    yaw_std_rad: float = Field(0.1, ge=0.0)
    """Std of the camera yaw, radians, applied every step the drone is operative."""


class CameraConfig(StrictModel):
    """The downward-looking camera's footprint: a circular sector centred on the yaw."""

    fov_deg: float = Field(60.0, gt=0.0, le=360.0)
    """Horizontal field of view of the RealSense R200, degrees."""
    range_m: float = Field(10.0, gt=0.0, le=1000.0)
    """Detection range estimated from field experiments, metres."""
    p_miss: float = Field(0.05, ge=0.0, le=1.0)
    """Probability that a target inside the sector is missed on one step."""
    range_noise_std_m: float = Field(0.3, ge=0.0)
    """Std of the depth-inferred range used to estimate a detected target's position, m."""
    bearing_noise_std_deg: float = Field(2.0, ge=0.0)
    """Std of the bearing used to estimate a detected target's position, degrees."""


class RewardConfig(StrictModel):
    """The paper's rewards (section IV-A), in the paper's units."""

    target_found: float = Field(900.0, ge=0.0)
    """Shared reward for each target the team newly detects."""
    step_cost: float = Field(0.1, ge=0.0)
    """Individual cost paid by each operative drone on every step."""
    crash_penalty: float = Field(500.0, ge=0.0)
    """Individual penalty for leaving the area (the drone is then inoperative)."""
    geofence_penalty: float = Field(0.0, ge=0.0)
    """Beyond the paper: individual penalty for a move the geofence (``geofence_m``) refuses;
    the drone stays operative. With ``crash_penalty``'s value, a move into the fence costs
    what a crash does, but the drone lives on to learn what to do instead."""


class ObservationConfig(StrictModel):
    """Which named features each drone observes; see ``envs.observation`` for the layout."""

    features: list[FeatureName] = Field(
        default_factory=lambda: list[FeatureName](["paper"]), min_length=1
    )
    """Feature groups, in order: ``paper``, ``time``, ``coverage``, ``frontier``,
    ``frontier_bearing``, ``stagnation``, ``wind``, ``prior``."""
    coverage_cell_m: float = Field(5.0, ge=0.5, le=1000.0)
    """Side of one cell of the coverage memory grid, metres (60 x 45 m -> 12 x 9 cells)."""
    coverage_probe: CoverageProbe = "centre"
    """The point of a cell a drone's camera must see for its memory to mark the cell swept:
    ``centre`` (every cell at its centre), or ``wall``: the cells along the area's edge at
    their point on the wall (the corner cells at the corner), inner cells at their centre.
    With ``centre`` a target within about 2 m of a wall lies in a cell marked swept although
    no camera has seen it, so the ``frontier`` features never send a drone back there. The
    ``frontier`` features point at the cell's centre unless ``frontier_target: probe``."""
    coverage_wall_inset_m: float = Field(0.0, ge=0.0)
    """With ``coverage_probe: wall``, how far inside the wall an edge cell's probe lies, metres
    (0: on the wall; a corner cell's probe is this far from both walls). Below half a cell."""
    frontier_target: FrontierTarget = "centre"
    """Where the ``frontier`` features point: the nearest unswept cell's ``centre``, or its
    ``probe`` point (the point that sweeps it; the same as the centre with ``coverage_probe:
    centre``)."""
    stagnation_steps: int = Field(100, ge=1, le=1_000_000)
    """The ``stagnation`` feature, steps since the drone's own memory last gained a cell,
    is divided by this and capped at 1 (or wrapped, ``stagnation_wrap``)."""
    stagnation_wrap: bool = False
    """``true``: the ``stagnation`` count wraps round (steps modulo ``stagnation_steps``, over
    it, a saw-tooth in [0, 1)) instead of staying at 1. A drone that stopped sweeping sees
    the value saturate and its observation repeat again (a greedy drone parked, turning its
    camera, turns for ever); wrapped, the value keeps changing. Measured, it did not stop the
    drones parking (why greedy drones park: docs/results/fig7-team-size.md)."""
    wall_distance_cap_m: float = Field(10.0, gt=0.0, le=10_000.0)
    """Wall distances are capped at this many metres and divided by it."""

    @model_validator(mode="after")
    def _unique_features(self) -> ObservationConfig:
        if len(set(self.features)) != len(self.features):
            raise ValueError(f"features must not repeat, got {self.features}")
        return self

    @model_validator(mode="after")
    def _inset_needs_wall_probes(self) -> ObservationConfig:
        if self.coverage_wall_inset_m > 0 and self.coverage_probe != "wall":
            raise ValueError(
                f"coverage_wall_inset_m = {self.coverage_wall_inset_m} moves the wall probes, "
                f"but coverage_probe is {self.coverage_probe!r}: set coverage_probe to 'wall' "
                "or the inset to 0"
            )
        return self


class TargetMotionConfig(StrictModel):
    """How the targets move during an episode (beyond the paper: off, ``static``, by default).

    A moving target keeps moving after it is found (it counts once) and is reflected at the
    walls, so it never leaves the area.
    """

    model: TargetMotionModel = "static"
    """``static`` (the paper), ``random_walk`` (every step a fresh uniformly random
    direction) or ``bounce`` (a constant velocity in a random direction drawn at the reset,
    reflected at the walls)."""
    speed_mps: float = Field(0.0, ge=0.0, le=MAX_TARGET_SPEED_MPS)
    """Speed of every target, m/s; must be > 0 for a moving model and 0 for ``static``."""

    @model_validator(mode="after")
    def _speed_fits_model(self) -> TargetMotionConfig:
        if self.model == "static" and self.speed_mps != 0.0:
            raise ValueError(
                f"speed_mps = {self.speed_mps} needs a moving model: set model to "
                "'random_walk' or 'bounce', or speed_mps to 0"
            )
        if self.model != "static" and self.speed_mps == 0.0:
            raise ValueError(f"model {self.model!r} needs speed_mps > 0 (m/s)")
        return self

    @property
    def enabled(self) -> bool:
        """The targets move."""
        return self.model != "static"


class WindConfig(StrictModel):
    """A drift added to every operative drone's motion (beyond the paper: off by default).

    The wind is the same for every drone of a world: ``velocity_mps`` plus, with
    ``gust_std_mps`` > 0, a gust per world that follows an Ornstein-Uhlenbeck process (each
    component stationary with that std and correlation time ``gust_time_constant_s``). A
    hovering drone drifts too, so the wind can blow it out of the area. The observation
    shows the wind only with the ``wind`` feature.
    """

    velocity_mps: tuple[float, float] = (0.0, 0.0)
    """Mean wind (east, north), m/s; each component within +/- 100."""
    gust_std_mps: float = Field(0.0, ge=0.0, le=MAX_WIND_MPS)
    """Stationary std of each gust component, m/s (0: no gusts)."""
    gust_time_constant_s: float = Field(10.0, gt=0.0, le=100_000.0)
    """Correlation time of the gusts, seconds."""

    @field_validator("velocity_mps", mode="before")
    @classmethod
    def _plain_numbers(cls, value: Any) -> Any:
        pair = "a pair of numbers [east, north] in m/s is expected"
        if isinstance(value, list | tuple):
            if len(value) != 2:
                raise ValueError(f"{pair}, got {len(value)} values")
            if any(isinstance(v, bool) for v in value):
                raise ValueError(f"{pair}, not booleans")
        return value

    @field_validator("velocity_mps")
    @classmethod
    def _bounded(cls, value: tuple[float, float]) -> tuple[float, float]:
        if not all(abs(v) <= MAX_WIND_MPS for v in value):  # also refuses NaN
            raise ValueError(f"each component must be within +/- {MAX_WIND_MPS} m/s")
        return value

    @property
    def enabled(self) -> bool:
        """Any wind blows."""
        return self.gust_std_mps > 0.0 or any(v != 0.0 for v in self.velocity_mps)


class ScheduledFailure(StrictModel):
    """Drone ``drone`` fails during its world's step number ``step`` (1 = the first step)."""

    drone: StrictInt = Field(ge=0, le=63)
    """Index of the failing drone (below ``n_drones``)."""
    step: StrictInt = Field(ge=1, le=1_000_000)
    """The world's step on which it fails (1 = the first step; at most ``max_steps``)."""


class FailureConfig(StrictModel):
    """Drones failing in flight (beyond the paper: off by default).

    A failing drone flies its step, then goes down where it is: it is inoperative for the
    rest of the episode as after a crash (no moves, no camera, reward 0 afterwards), but it
    is counted as a failure, not a crash (``failed`` in the world, ``failures`` in the
    episode statistics).
    """

    probability_per_step: float = Field(0.0, ge=0.0, le=1.0)
    """Probability that an operative drone fails on one step, independently per drone."""
    scheduled: list[ScheduledFailure] = Field(default_factory=list, max_length=64)
    """Failures at given steps, e.g. ``[{drone: 0, step: 50}]``; one per drone at most."""
    crash_penalty: bool = False
    """Charge the failing drone ``reward.crash_penalty`` on the step it fails."""

    @model_validator(mode="after")
    def _one_per_drone(self) -> FailureConfig:
        drones = [f.drone for f in self.scheduled]
        if len(set(drones)) != len(drones):
            raise ValueError(f"scheduled names a drone twice: {drones}")
        return self

    @property
    def enabled(self) -> bool:
        """Any drone may fail."""
        return self.probability_per_step > 0.0 or bool(self.scheduled)


class WorldConfig(StrictModel):
    """The search world: area, team, targets, dynamics, camera, rewards, observations."""

    area_width_m: float = Field(60.0, gt=0.0, le=10_000.0)
    """East-west extent of the KRI drone cage, metres."""
    area_height_m: float = Field(45.0, gt=0.0, le=10_000.0)
    """North-south extent of the cage, metres."""
    dt_s: float = Field(1.0, gt=0.0, le=60.0)
    """Duration of one step, seconds."""
    max_steps: int = Field(900, ge=1, le=1_000_000)
    """Episode limit in steps (battery life 900 s at 1 s per step)."""
    n_drones: int = Field(3, ge=1, le=64)
    """Team size."""
    n_targets: int = Field(3, ge=1, le=1024)
    """Targets, placed at random in the area every episode: uniformly, or following
    ``targets_prior`` (static unless ``targets_motion`` moves them)."""
    start: StartPattern = "corner"
    """Start pattern: ``corner`` (all drones together near the bottom-left corner, as the
    paper), ``random`` (uniform inside the margin), ``edge`` (spread along the south edge)."""
    start_margin_m: float = Field(3.0, ge=0.0)
    """Distance of the start point from each wall, metres."""
    speed_mps: float = Field(1.0, gt=0.0, le=1000.0)
    """Commanded speed of a move action, m/s."""
    yaw_step_deg: float = Field(30.0, gt=0.0, lt=360.0)
    """Camera rotation of one yaw action, degrees."""
    geofence_m: float | None = Field(None, gt=0.0)
    """Beyond the paper (``None``, off, by default): each drone's flight controller refuses a
    move toward a wall nearer than this many metres, and the drone hovers that step instead
    (it keeps its heading, its camera holds, it pays the step cost). Noise or wind can still
    carry a drone out. ``agents.baselines.safe_wall_margin_m`` gives a margin from which no
    move crosses a wall under the configured noise (1.6 m in the paper's world)."""
    noise: NoiseConfig = Field(default_factory=NoiseConfig)
    camera: CameraConfig = Field(default_factory=CameraConfig)
    reward: RewardConfig = Field(default_factory=RewardConfig)
    observation: ObservationConfig = Field(default_factory=ObservationConfig)
    targets_motion: TargetMotionConfig = Field(default_factory=TargetMotionConfig)
    targets_prior: TargetsPriorConfig | None = None
    """Beyond the paper (``None``, uniform targets, by default): where targets are likely,
    as Gaussian ``hot_spots`` or a ``file`` of cell masses (``envs.prior``). Targets are drawn
    from it over the coverage cells; the ``prior`` feature and ``prior_lawnmower`` read it."""
    wind: WindConfig = Field(default_factory=WindConfig)
    failures: FailureConfig = Field(default_factory=FailureConfig)
    episode_draws: EpisodeDrawsConfig | None = None
    """Beyond the paper (``None``, nothing drawn, by default): options drawn afresh for every
    world at every reset instead of fixed (``envs.draws``): ``failures``, ``wind``,
    ``targets_motion``, ``targets_prior``, each a range or a choice and an ``off_share``. An
    option drawn here must not also be set above."""

    @model_validator(mode="after")
    def _drawn_or_fixed(self) -> WorldConfig:
        refuse_fixed_and_drawn(self)
        return self

    @model_validator(mode="after")
    def _failures_fit_the_team(self) -> WorldConfig:
        for i, f in enumerate(self.failures.scheduled):
            if f.drone >= self.n_drones:
                raise ValueError(
                    f"failures.scheduled.{i}.drone = {f.drone}, but n_drones = {self.n_drones} "
                    f"(drones 0..{self.n_drones - 1})"
                )
            if f.step > self.max_steps:
                raise ValueError(
                    f"failures.scheduled.{i}.step = {f.step} is beyond max_steps = "
                    f"{self.max_steps}: the episode never gets there"
                )
        return self

    @model_validator(mode="after")
    def _hot_spots_in_the_area(self) -> WorldConfig:
        prior = self.targets_prior
        for i, spot in enumerate(prior.hot_spots if prior is not None else []):
            x, y = spot.centre_m
            if not (0 <= x <= self.area_width_m and 0 <= y <= self.area_height_m):
                raise ValueError(
                    f"targets_prior.hot_spots.{i}.centre_m = [{x:g}, {y:g}] lies outside the "
                    f"{self.area_width_m:g} x {self.area_height_m:g} m area: x must be in "
                    f"[0, {self.area_width_m:g}] and y in [0, {self.area_height_m:g}]"
                )
        return self

    @model_validator(mode="after")
    def _area_fits_start(self) -> WorldConfig:
        side = min(self.area_width_m, self.area_height_m)
        if side <= 2 * self.start_margin_m:
            raise ValueError(
                f"start_margin_m = {self.start_margin_m} does not fit the "
                f"{self.area_width_m} x {self.area_height_m} m area: it must be below half "
                f"the shorter side ({side / 2} m)"
            )
        return self

    @model_validator(mode="after")
    def _geofence_fits_the_area(self) -> WorldConfig:
        side = min(self.area_width_m, self.area_height_m)
        if self.geofence_m is None and self.reward.geofence_penalty:
            raise ValueError(
                f"reward.geofence_penalty = {self.reward.geofence_penalty} needs a geofence: "
                "set geofence_m, or the penalty to 0"
            )
        if self.geofence_m is not None and self.geofence_m >= side / 2:
            raise ValueError(
                f"geofence_m = {self.geofence_m} leaves no room to move in the "
                f"{self.area_width_m} x {self.area_height_m} m area: it must be below half "
                f"the shorter side ({side / 2} m)"
            )
        return self

    @model_validator(mode="after")
    def _grid_is_bounded(self) -> WorldConfig:
        rows, cols = self.grid_shape
        if rows * cols > MAX_COVERAGE_CELLS:
            raise ValueError(
                f"observation.coverage_cell_m = {self.observation.coverage_cell_m} cuts the "
                f"{self.area_width_m} x {self.area_height_m} m area into {rows * cols:,} "
                f"coverage cells (at most {MAX_COVERAGE_CELLS:,}): use larger cells"
            )
        return self

    @model_validator(mode="after")
    def _inset_fits_a_cell(self) -> WorldConfig:
        rows, cols = self.grid_shape
        # only an axis of more than one cell moves its edge probes (``camera.probe_axis``)
        sides = [side / n for side, n in ((self.area_width_m, cols), (self.area_height_m, rows))]
        half = min((cell for cell, n in zip(sides, (cols, rows), strict=True) if n > 1), default=0)
        half /= 2
        inset = self.observation.coverage_wall_inset_m
        if half > 0 and inset >= half:
            raise ValueError(
                f"observation.coverage_wall_inset_m = {inset} must be below half a coverage "
                f"cell ({half:g} m with coverage_cell_m = {self.observation.coverage_cell_m})"
            )
        return self

    @property
    def dynamic(self) -> bool:
        """Any of the beyond-the-paper options (moving targets, wind, failures) is on or drawn."""
        d = self.episode_draws
        drawn = d is not None and any(s is not None for s in d.sections()[:3])
        return drawn or self.targets_motion.enabled or self.wind.enabled or self.failures.enabled

    @property
    def grid_shape(self) -> tuple[int, int]:
        """Coverage grid as (rows along y, columns along x)."""
        cell = self.observation.coverage_cell_m
        cols = max(1, round(self.area_width_m / cell))
        rows = max(1, round(self.area_height_m / cell))
        return rows, cols

    def prior_masses(self) -> np.ndarray:
        """(rows, cols) share of the targets in each coverage cell, summing to 1.

        The cells of ``grid_shape`` (row 0 at the south wall); ``targets_prior``'s masses, or
        uniform without one.
        """
        rows, cols = self.grid_shape
        return cell_masses(self.targets_prior, self.area_width_m, self.area_height_m, rows, cols)

    def max_team_return(self, steps: int) -> float:
        """Best possible team return if all targets are found in ``steps`` steps, no crash."""
        r = self.reward
        return self.n_targets * r.target_found - r.step_cost * self.n_drones * steps
