"""Per-episode draws of the world's options (``world.episode_draws``): domain randomization.

The options beyond the paper (``failures``, ``wind``, ``targets_motion``, ``targets_prior``)
are fixed for a whole run. ``world.episode_draws`` instead draws them afresh for every world
at every reset, independently per world and per option, so one batch of B worlds holds calm
and windy worlds, failures and none, static and moving targets, uniform and hot-spot priors:
what a policy trained on it must cope with, and what makes the prior worth observing. Each
section gives a range ``[low, high]`` (drawn uniformly) or a choice per quantity, and
``off_share``, the probability that a world gets the option off that episode:

* ``failures``: ``probability_per_step`` in its range (``failures.scheduled`` and
  ``failures.crash_penalty`` still apply as set).
* ``wind``: a mean wind of ``speed_mps`` in its range, blowing from a uniformly random
  direction, with gusts of std ``gust_ratio`` x that speed per component (``gust_ratio`` in
  its range; the correlation time is ``wind.gust_time_constant_s``).
* ``targets_motion``: a model among ``models`` (uniformly) at ``speed_mps`` in its range.
* ``targets_prior``: ``hot_spots`` Gaussian spots (a count in its range), each centred
  uniformly in the area with ``sigma_m`` in its range; they hold ``mass_in_spots`` of the
  targets (equal shares), the rest is uniform. Off: the uniform prior.

Absent (``null``, the default) the world is what it was, bit for bit. Setting an option and
drawing it is refused (``envs.config.WorldConfig``).

Random numbers: the draws have their own stream, a fifth child of the world's seed (beside
the core's three and the dynamics' fourth), split into one child per section, so adding a
draw shifts no other stream and no other section's draws. Every reset draws a fixed number
of uniforms per world and section, for the reset worlds only: the same seed gives the same
draws, and a partial reset redraws only its worlds. The values drawn are reported with each
episode's statistics (``DRAW_KEYS``) so that an evaluation can set its return against them.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from pydantic import Field, field_validator

from dronesearch.envs.prior import MAX_HOT_SPOTS, hot_spot_cells
from dronesearch.envs.strict import StrictModel

MAX_TARGET_SPEED_MPS = 100.0
MAX_WIND_MPS = 100.0
MAX_GUST_RATIO = 10.0
MAX_SIGMA_M = 100_000.0
MOTION_MODELS = ("static", "random_walk", "bounce")
"""The ``target_motion`` codes of ``EpisodeDraws``: 0 static, 1 random walk, 2 bounce."""
MovingModel = Literal["random_walk", "bounce"]


def _pair(value: Any, what: str) -> Any:
    """Refuse anything but two numbers ``[low, high]`` (YAML booleans included)."""
    if not isinstance(value, list | tuple) or len(value) != 2:
        raise ValueError(f"a range [low, high] of {what} is expected")
    if any(isinstance(v, bool) or not isinstance(v, int | float) for v in value):
        raise ValueError(f"a range [low, high] of {what} is expected, not {list(value)}")
    return value


def _ordered(value: tuple[float, float], low: float, high: float, above: bool) -> Any:
    """Check ``low <= value[0] <= value[1] <= high`` (``value[0] > low`` with ``above``)."""
    a, b = value
    edge = f"({low:g}, {high:g}]" if above else f"[{low:g}, {high:g}]"
    if not all(math.isfinite(v) for v in value):
        raise ValueError(f"both ends must be finite numbers in {edge}")
    if a > b:
        raise ValueError(f"low {a:g} is above high {b:g}: give [low, high] with low <= high")
    if (a <= low if above else a < low) or b > high:
        raise ValueError(f"both ends must lie in {edge}")
    return value


class _Drawn(StrictModel):
    """What every section has: the share of episodes with the option off."""

    off_share: float = Field(0.0, ge=0.0, le=1.0)
    """Probability that a world gets the option off for an episode (0: always on)."""


class FailureDraws(_Drawn):
    """Drones failing in flight, drawn per world and episode (``failures``)."""

    probability_per_step: tuple[float, float]
    """Range [low, high] of ``failures.probability_per_step``, within [0, 1]."""

    @field_validator("probability_per_step", mode="before")
    @classmethod
    def _a_range(cls, value: Any) -> Any:
        return _pair(value, "probabilities")

    @field_validator("probability_per_step")
    @classmethod
    def _in_bounds(cls, value: tuple[float, float]) -> Any:
        return _ordered(value, 0.0, 1.0, above=False)


class WindDraws(_Drawn):
    """A mean wind and gusts, drawn per world and episode (``wind``)."""

    speed_mps: tuple[float, float]
    """Range [low, high] of the mean wind's speed, m/s, within [0, 100]; it blows from a
    uniformly random direction."""
    gust_ratio: tuple[float, float] = (0.0, 0.0)
    """Range [low, high] of the gusts' std (each component) over the drawn speed, within
    [0, 10]: 0.5 at 0.2 m/s is ``wind.gust_std_mps`` 0.1. [0, 0]: no gusts."""

    @field_validator("speed_mps", "gust_ratio", mode="before")
    @classmethod
    def _a_range(cls, value: Any) -> Any:
        return _pair(value, "numbers")

    @field_validator("speed_mps")
    @classmethod
    def _speed_in_bounds(cls, value: tuple[float, float]) -> Any:
        return _ordered(value, 0.0, MAX_WIND_MPS, above=False)

    @field_validator("gust_ratio")
    @classmethod
    def _ratio_in_bounds(cls, value: tuple[float, float]) -> Any:
        return _ordered(value, 0.0, MAX_GUST_RATIO, above=False)


class TargetMotionDraws(_Drawn):
    """Moving targets, drawn per world and episode (``targets_motion``); off: static."""

    models: list[MovingModel] = Field(
        default_factory=lambda: list[MovingModel](["random_walk", "bounce"]), min_length=1
    )
    """Moving models to choose from, uniformly: ``random_walk``, ``bounce`` (static targets
    come from ``off_share``)."""
    speed_mps: tuple[float, float]
    """Range [low, high] of the targets' speed, m/s, within (0, 100]."""

    @field_validator("models", mode="before")
    @classmethod
    def _moving(cls, value: Any) -> Any:
        if isinstance(value, list | tuple) and "static" in value:
            raise ValueError(
                "static is not drawn as a model (allowed: random_walk, bounce); off_share gives "
                "the share of static episodes"
            )
        if isinstance(value, list | tuple) and len(set(map(str, value))) != len(value):
            raise ValueError(f"models must not repeat, got {list(value)}")
        return value

    @field_validator("speed_mps", mode="before")
    @classmethod
    def _a_range(cls, value: Any) -> Any:
        return _pair(value, "speeds")

    @field_validator("speed_mps")
    @classmethod
    def _in_bounds(cls, value: tuple[float, float]) -> Any:
        return _ordered(value, 0.0, MAX_TARGET_SPEED_MPS, above=True)


class PriorDraws(_Drawn):
    """A random hot-spot prior, drawn per world and episode (``targets_prior``); off: uniform."""

    hot_spots: tuple[int, int]
    """Range [low, high] of the number of hot spots, whole numbers within [1, 64]."""
    sigma_m: tuple[float, float]
    """Range [low, high] of each spot's sigma, metres, within (0, 100000]."""
    mass_in_spots: tuple[float, float]
    """Range [low, high] of the share of the targets in the spots (equal shares; the rest
    uniform over the area), within [0, 1]."""

    @field_validator("hot_spots", mode="before")
    @classmethod
    def _whole(cls, value: Any) -> Any:
        _pair(value, "whole numbers")
        if not all(float(v).is_integer() for v in value):
            raise ValueError(f"a range [low, high] of whole numbers is expected, not {value}")
        return [int(v) for v in value]

    @field_validator("sigma_m", "mass_in_spots", mode="before")
    @classmethod
    def _a_range(cls, value: Any) -> Any:
        return _pair(value, "numbers")

    @field_validator("hot_spots")
    @classmethod
    def _count_in_bounds(cls, value: tuple[int, int]) -> Any:
        return _ordered(value, 1, MAX_HOT_SPOTS, above=False)

    @field_validator("sigma_m")
    @classmethod
    def _sigma_in_bounds(cls, value: tuple[float, float]) -> Any:
        return _ordered(value, 0.0, MAX_SIGMA_M, above=True)

    @field_validator("mass_in_spots")
    @classmethod
    def _mass_in_bounds(cls, value: tuple[float, float]) -> Any:
        return _ordered(value, 0.0, 1.0, above=False)


class EpisodeDrawsConfig(StrictModel):
    """Options drawn afresh for every world at every reset (beyond the paper: none by default).

    Each section draws the world option of the same name (see ``envs.draws``); an option
    drawn here must not also be set.
    """

    failures: FailureDraws | None = None
    """Drone failures per episode, e.g. ``{probability_per_step: [0.0001, 0.0004],
    off_share: 0.25}``."""
    wind: WindDraws | None = None
    """Wind per episode, e.g. ``{speed_mps: [0, 0.3], gust_ratio: [0, 0.5]}``."""
    targets_motion: TargetMotionDraws | None = None
    """Target motion per episode, e.g. ``{models: [random_walk, bounce], speed_mps: [0.02,
    0.2]}``."""
    targets_prior: PriorDraws | None = None
    """A hot-spot prior per episode, e.g. ``{hot_spots: [1, 3], sigma_m: [3, 8],
    mass_in_spots: [0.5, 0.9]}``."""

    @property
    def any(self) -> bool:
        """Something is drawn."""
        return any(s is not None for s in self.sections())

    def sections(self) -> tuple[_Drawn | None, ...]:
        """The four sections in stream order: failures, wind, targets_motion, targets_prior."""
        return (self.failures, self.wind, self.targets_motion, self.targets_prior)


DRAW_KEYS: dict[str, tuple[str, ...]] = {
    "failures": ("failure_probability",),
    "wind": ("wind_speed_mps", "wind_direction_rad", "gust_std_mps"),
    "targets_motion": ("target_motion", "target_speed_mps"),
    "targets_prior": ("prior_spots", "prior_mass_in_spots"),
}
"""Episode statistics each drawn section adds (``envs.results.episode_stats``): the values of
the episode's world; ``target_motion`` is a code of ``MOTION_MODELS``."""
ALL_DRAW_KEYS = tuple(k for keys in DRAW_KEYS.values() for k in keys)


def _span(u: np.ndarray, bounds: tuple[float, float]) -> np.ndarray:
    """Uniforms in [0, 1) mapped onto [low, high]."""
    low, high = bounds
    return np.asarray(low + (high - low) * u)


class EpisodeDraws:
    """Each world's drawn options as (B,) arrays, and the stream that draws them.

    :param spec: the ``world.episode_draws`` section.
    :param n_worlds: B.
    :param area_m: (width, height) of the area, metres.
    :param grid: (rows, cols) of the coverage cells the prior is laid over.
    """

    def __init__(
        self,
        spec: EpisodeDrawsConfig,
        n_worlds: int,
        area_m: tuple[float, float],
        grid: tuple[int, int],
    ) -> None:
        b = n_worlds
        self.spec = spec
        self.area_m, self.grid = area_m, grid
        self.failure_probability = np.zeros(b)
        """(B,) probability per step that an operative drone fails."""
        self.wind_speed_mps = np.zeros(b)
        """(B,) speed of the mean wind, m/s."""
        self.wind_direction_rad = np.zeros(b)
        """(B,) direction the mean wind blows toward, radians from east, counterclockwise."""
        self.gust_std_mps = np.zeros(b)
        """(B,) stationary std of each gust component, m/s."""
        self.target_motion = np.zeros(b, dtype=np.int64)
        """(B,) the targets' model, a code of ``MOTION_MODELS`` (0 static)."""
        self.target_speed_mps = np.zeros(b)
        """(B,) the targets' speed, m/s (0 static)."""
        self.prior_spots = np.zeros(b, dtype=np.int64)
        """(B,) hot spots of the world's prior (0: uniform)."""
        self.prior_mass_in_spots = np.zeros(b)
        """(B,) share of the targets in the spots (0: uniform)."""
        rows, cols = grid
        self.prior_cells: np.ndarray | None = None
        """(B, rows x cols) each world's prior mass per coverage cell (row-major, summing to
        1), with drawn priors; None otherwise."""
        if spec.targets_prior is not None:
            self.prior_cells = np.full((b, rows * cols), 1.0 / (rows * cols))
        self.rngs = [np.random.default_rng() for _ in spec.sections()]

    def seed(self, seq: np.random.SeedSequence) -> None:
        """Seed one stream per section from the world's draws sequence (one child each)."""
        self.rngs = [np.random.Generator(np.random.PCG64(s)) for s in seq.spawn(4)]

    def draw(self, idx: np.ndarray) -> None:
        """Draw every drawn option afresh for the worlds ``idx`` (a fixed-size draw each)."""
        m, s = idx.size, self.spec
        rng_f, rng_w, rng_m, rng_p = self.rngs
        if s.failures is not None:
            u = rng_f.random((m, 2))
            p = _span(u[:, 1], s.failures.probability_per_step)
            self.failure_probability[idx] = np.where(u[:, 0] < s.failures.off_share, 0.0, p)
        if s.wind is not None:
            u = rng_w.random((m, 4))
            on = u[:, 0] >= s.wind.off_share
            speed = np.where(on, _span(u[:, 1], s.wind.speed_mps), 0.0)
            self.wind_speed_mps[idx] = speed
            self.wind_direction_rad[idx] = np.where(on, np.pi * (2 * u[:, 2] - 1), 0.0)
            self.gust_std_mps[idx] = speed * _span(u[:, 3], s.wind.gust_ratio)
        if s.targets_motion is not None:
            u = rng_m.random((m, 3))
            on = u[:, 0] >= s.targets_motion.off_share
            codes = np.array([MOTION_MODELS.index(x) for x in s.targets_motion.models])
            pick = np.minimum((u[:, 1] * codes.size).astype(np.int64), codes.size - 1)
            self.target_motion[idx] = np.where(on, codes[pick], 0)
            speed = _span(u[:, 2], s.targets_motion.speed_mps)
            self.target_speed_mps[idx] = np.where(on, speed, 0.0)
        if s.targets_prior is not None:
            self._draw_prior(idx, rng_p, s.targets_prior)

    def _draw_prior(self, idx: np.ndarray, rng: np.random.Generator, p: PriorDraws) -> None:
        """A hot-spot prior (or, off, the uniform one) for each world of ``idx``."""
        m, k_max = idx.size, p.hot_spots[1]
        u = rng.random((m, 3 + 3 * k_max))
        on = u[:, 0] >= p.off_share
        low, high = p.hot_spots
        k = np.minimum(low + (u[:, 1] * (high - low + 1)).astype(np.int64), high)
        k = np.where(on, k, 0)
        share = np.where(on, _span(u[:, 2], p.mass_in_spots), 0.0)
        spots = u[:, 3:].reshape(m, k_max, 3)
        centres = spots[..., :2] * np.asarray(self.area_m)
        sigmas = _span(spots[..., 2], p.sigma_m)
        used = np.arange(k_max) < k[:, None]
        weights = np.where(used, share[:, None] / np.maximum(k, 1)[:, None], 0.0)
        assert self.prior_cells is not None
        cells = hot_spot_cells(centres, sigmas, weights, 1.0 - share, self.area_m, self.grid)
        self.prior_cells[idx] = cells.reshape(m, -1)
        self.prior_spots[idx] = k
        self.prior_mass_in_spots[idx] = share

    def wind_velocity(self, idx: np.ndarray) -> np.ndarray:
        """(M, 2) the mean wind (east, north) of the worlds ``idx``, m/s."""
        theta = self.wind_direction_rad[idx]
        return np.stack([np.cos(theta), np.sin(theta)], axis=-1) * self.wind_speed_mps[idx, None]

    def stats(self, idx: np.ndarray) -> dict[str, np.ndarray]:
        """The drawn values of the worlds ``idx``, by the ``DRAW_KEYS`` of the drawn sections."""
        names = ("failures", "wind", "targets_motion", "targets_prior")
        out: dict[str, np.ndarray] = {}
        for name, section in zip(names, self.spec.sections(), strict=True):
            if section is not None:
                out.update({key: getattr(self, key)[idx].copy() for key in DRAW_KEYS[name]})
        return out


def refuse_fixed_and_drawn(world: Any) -> None:
    """Raise ``ValueError`` if ``world`` (a ``WorldConfig``) sets an option it also draws."""
    spec: EpisodeDrawsConfig | None = world.episode_draws
    if spec is None:
        return
    fixed = []
    if spec.failures is not None and world.failures.probability_per_step > 0:
        fixed.append(("failures", "probability_per_step", world.failures.probability_per_step))
    if spec.wind is not None:
        if any(v != 0 for v in world.wind.velocity_mps):
            fixed.append(("wind", "velocity_mps", list(world.wind.velocity_mps)))
        if world.wind.gust_std_mps > 0:
            fixed.append(("wind", "gust_std_mps", world.wind.gust_std_mps))
    if spec.targets_motion is not None and world.targets_motion.model != "static":
        fixed.append(("targets_motion", "model", world.targets_motion.model))
    if spec.targets_prior is not None and world.targets_prior is not None:
        fixed.append(("targets_prior", "", "a prior"))
    if fixed:
        section, key, value = fixed[0]
        path = f"{section}.{key}" if key else section
        shown = f"{path} = {value!r}" if key else f"{path} is set"
        raise ValueError(
            f"{shown}, and episode_draws.{section} draws it per episode: give one of them "
            f"(remove {path}, or episode_draws.{section})"
        )
