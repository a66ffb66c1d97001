"""Beyond the paper: moving targets, wind and drone failures in the batched core.

The paper's conclusion names its future work: targets that move during the episode and
external uncertainties such as wind. Each is an option of the world (``WorldConfig``'s
``targets_motion``, ``wind`` and ``failures`` sections), off by default. This module holds
their state and their step; ``envs.core.BatchedSearchWorld`` builds one ``TargetMotion``,
``Wind`` or ``Failures`` only for an option that is on and otherwise does no work at all, so
the paper's world keeps its random streams, its trajectories (bit for bit,
``tests/test_paper_world_fingerprint.py``) and its speed.

Random numbers: each option has its own stream, spawned from the world's seed beside the
three streams of the core (``events`` below), with a fixed-size draw per step whatever the
actions, so two policies on one seed meet the same target motions, gusts and failures.

* Moving targets: ``random_walk`` takes a step of ``speed_mps * dt_s`` in a fresh uniformly
  random direction every step; ``bounce`` keeps the velocity drawn at the reset. Both are
  reflected at the walls, found targets keep moving (they count once), and frozen worlds
  (ended, ``autoreset=False``) stand still. A short trail of past positions is kept for
  rendering; the true position at detection is kept for the localisation error.
* Wind: ``velocity_mps`` plus a per-world Ornstein-Uhlenbeck gust, the same for every drone
  of a world, added to every operative drone's displacement before the wall check (a
  hovering drone drifts, and can be blown out: that is a crash).
* Failures: a drone fails with ``probability_per_step`` on a step, or on its scheduled step;
  it flies that step, then goes down (no camera from that step on) and is inoperative for the
  rest of the episode, counted apart from crashes.

Each option holds its parameters per world, as (B,) arrays (the config's value in every
world), so that ``world.episode_draws`` (``envs.draws``) can give each world its own at each
reset: ``WorldDynamics.reset`` copies the reset worlds' draws in. A drawn option draws its
per-step numbers whatever each world's draw (a calm world still draws gust noise, scaled by
0), so the draw per step keeps its fixed size.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.draws import MOTION_MODELS, EpisodeDraws

TRAIL_STEPS = 30
"""Past target positions kept for the rendered trails."""
_F = np.float32


class BatchedSearchWorld(Protocol):
    """The arrays of ``envs.core.BatchedSearchWorld`` these dynamics read and write."""

    n_targets: int
    pos: np.ndarray
    """(B, N, 2) drone positions, m."""
    speed: np.ndarray
    operative: np.ndarray
    failed: np.ndarray
    """(B, N) drone failed this episode."""
    failures: np.ndarray
    """(B,) failures this episode."""
    wind_mps: np.ndarray
    """(B, 2) the current wind, m/s."""
    targets: np.ndarray
    found: np.ndarray
    t: np.ndarray
    draws: EpisodeDraws | None
    """Each world's drawn options (``world.episode_draws``), or None."""


def fold_into(x: np.ndarray, size: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Reflect coordinates into [0, size] at the walls, any number of times.

    :returns: the folded coordinates and where the motion's direction is reversed (an odd
        number of reflections), both the shape of ``x``.
    """
    m = np.mod(x, 2 * size)
    flipped = m > size
    return np.where(flipped, 2 * size - m, m), flipped


class TargetMotion:
    """Moving targets: their step, their trail and their positions at detection."""

    def __init__(self, cfg: WorldConfig, n_worlds: int, drawn: bool = False) -> None:
        self.cfg = cfg
        b, k = n_worlds, cfg.n_targets
        model = cfg.targets_motion.model
        spec = None if cfg.episode_draws is None else cfg.episode_draws.targets_motion
        models = spec.models if drawn and spec is not None else [model]
        self.bounces = "bounce" in models
        """Some world may bounce: directions are drawn at resets and reflected."""
        self.walks = "random_walk" in models
        """Some world may walk: a fresh direction is drawn for every target every step."""
        self.bounce = np.full(b, model == "bounce")
        """(B,) the world's targets bounce (else they walk, or stand with a step of 0)."""
        self.step_m = np.full(b, cfg.targets_motion.speed_mps * cfg.dt_s, dtype=_F)
        """(B,) distance a target moves in one step, metres."""
        self.dt = cfg.dt_s
        self.area = np.array([cfg.area_width_m, cfg.area_height_m], dtype=_F)
        self.velocity = np.zeros((b, k, 2), dtype=_F)
        """(B, T, 2) unit direction of each target (``bounce``; reflected at the walls)."""
        self.trail = np.zeros((TRAIL_STEPS, b, k, 2), dtype=_F)
        """Ring of the last positions; row ``clock % TRAIL_STEPS`` is the newest."""
        self.clock = 0
        self.rng = np.random.default_rng()

    def seed(self, seq: np.random.SeedSequence) -> None:
        """Seed the motion's own stream."""
        self.rng = np.random.Generator(np.random.PCG64(seq))

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Restore a checkpoint's copy; one made before the per-world parameters gets them."""
        if "bounces" not in state:  # one model and speed for every world
            b, bounce = state["velocity"].shape[0], bool(state["bounce"])
            step_m = np.full(b, state["step_m"], dtype=_F)
            state.update(bounces=bounce, walks=not bounce, bounce=np.full(b, bounce))
            state.update(step_m=step_m, dt=state["cfg"].dt_s)
        self.__dict__.update(state)

    def take(self, draws: EpisodeDraws, idx: np.ndarray) -> None:
        """The drawn models and speeds of the worlds ``idx``."""
        self.bounce[idx] = draws.target_motion[idx] == MOTION_MODELS.index("bounce")
        self.step_m[idx] = draws.target_speed_mps[idx] * self.dt

    def reset(self, world: BatchedSearchWorld, idx: np.ndarray) -> None:
        """New directions (``bounce``) and a fresh trail for the worlds ``idx``."""
        if self.bounces:
            theta = self.rng.uniform(-np.pi, np.pi, size=(idx.size, world.n_targets))
            self.velocity[idx] = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
        self.trail[:, idx] = world.targets[idx]

    def step(self, world: BatchedSearchWorld, live: np.ndarray) -> None:
        """Move the targets of the live worlds by one step, reflected at the walls."""
        direction = self.velocity
        if self.walks:
            theta = self.rng.uniform(-np.pi, np.pi, size=world.found.shape).astype(_F)
            direction = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
            if self.bounces:  # drawn: each world its own model
                direction = np.where(self.bounce[:, None, None], self.velocity, direction)
        moved = world.targets + (self.step_m * live)[:, None, None] * direction
        world.targets[:], flipped = fold_into(moved, self.area)
        if self.bounces:
            self.velocity[flipped] *= -1
        self.clock += 1
        self.trail[self.clock % TRAIL_STEPS] = world.targets

    def trail_of(self, world: BatchedSearchWorld, index: int) -> np.ndarray:
        """World ``index``'s target trail, oldest first: (L, T, 2), L <= ``TRAIL_STEPS``."""
        n = int(min(world.t[index] + 1, TRAIL_STEPS))
        rows = (self.clock - np.arange(n - 1, -1, -1)) % TRAIL_STEPS
        return self.trail[rows, index]


class Wind:
    """A mean wind plus per-world Ornstein-Uhlenbeck gusts; the drift of operative drones."""

    def __init__(self, cfg: WorldConfig, n_worlds: int, drawn: bool = False) -> None:
        w = cfg.wind
        spec = None if cfg.episode_draws is None else cfg.episode_draws.wind
        self.gusty = w.gust_std_mps > 0 or (drawn and spec is not None and spec.gust_ratio[1] > 0)
        """Some world may gust: gust noise is drawn every step."""
        self.mean = np.tile(np.array(w.velocity_mps, dtype=_F), (n_worlds, 1))
        """(B, 2) each world's mean wind, m/s."""
        self.gust_std = np.full((n_worlds, 1), w.gust_std_mps)
        """(B, 1) each world's stationary gust std, m/s."""
        self.decay = float(np.exp(-cfg.dt_s / w.gust_time_constant_s))
        self.kick = self.gust_std * np.sqrt(1.0 - self.decay**2)
        """(B, 1) std of a step's gust kick, m/s."""
        self.dt = _F(cfg.dt_s)
        self.gust = np.zeros((n_worlds, 2))
        """(B, 2) current gust, m/s (float64: the process runs for many steps)."""
        self.rng = np.random.default_rng()

    def seed(self, seq: np.random.SeedSequence) -> None:
        """Seed the gusts' own stream."""
        self.rng = np.random.Generator(np.random.PCG64(seq))

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Restore a checkpoint's copy; one made before the per-world parameters gets them."""
        if "gusty" not in state:  # one mean wind and gust std for every world
            b, std = state["gust"].shape[0], float(state["gust_std"])
            state.update(gusty=std > 0, mean=np.tile(state["mean"], (b, 1)))
            state.update(gust_std=np.full((b, 1), std), kick=np.full((b, 1), state["kick"]))
        self.__dict__.update(state)

    def take(self, draws: EpisodeDraws, idx: np.ndarray) -> None:
        """The drawn mean winds and gust stds of the worlds ``idx``."""
        self.mean[idx] = draws.wind_velocity(idx)
        self.gust_std[idx, 0] = draws.gust_std_mps[idx]
        self.kick[idx] = self.gust_std[idx] * np.sqrt(1.0 - self.decay**2)

    def reset(self, world: BatchedSearchWorld, idx: np.ndarray) -> None:
        """Gusts of the worlds ``idx`` drawn from the stationary distribution."""
        if self.gusty:
            self.gust[idx] = self.gust_std[idx] * self.rng.standard_normal((idx.size, 2))
        world.wind_mps[idx] = self.mean[idx] + self.gust[idx]

    def drift(self, world: BatchedSearchWorld, acted: np.ndarray) -> None:
        """Advance the gusts one step and blow every drone that acts along the wind."""
        if self.gusty:
            noise = self.rng.standard_normal(self.gust.shape)
            self.gust = self.decay * self.gust + self.kick * noise
            world.wind_mps[:] = self.mean + self.gust
        world.pos += (world.wind_mps * self.dt)[:, None, :] * acted[..., None]


class Failures:
    """Drones failing in flight: a per-step probability and scheduled failures."""

    def __init__(self, cfg: WorldConfig, n_worlds: int, drawn: bool = False) -> None:
        f = cfg.failures
        self.random = drawn or f.probability_per_step > 0
        """Some world may fail at random: a uniform is drawn per drone every step."""
        self.p = np.full(n_worlds, f.probability_per_step)
        """(B,) each world's failure probability per drone and step."""
        self.drones = np.array([s.drone for s in f.scheduled], dtype=np.intp)
        self.steps = np.array([s.step for s in f.scheduled], dtype=np.int64)
        self.penalty = cfg.reward.crash_penalty if f.crash_penalty else 0.0
        self.rng = np.random.default_rng()

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Restore a checkpoint's copy; one made before the per-world parameters gets them."""
        if "random" not in state:  # one probability for every world (broadcast)
            state.update(random=state["p"] > 0, p=np.full(1, state["p"]))
        self.__dict__.update(state)

    def take(self, draws: EpisodeDraws, idx: np.ndarray) -> None:
        """The drawn failure probabilities of the worlds ``idx``."""
        self.p[idx] = draws.failure_probability[idx]

    def seed(self, seq: np.random.SeedSequence) -> None:
        """Seed the failures' own stream."""
        self.rng = np.random.Generator(np.random.PCG64(seq))

    def draw(self, world: BatchedSearchWorld, flying: np.ndarray) -> np.ndarray | None:
        """(B, N) drones among ``flying`` that fail on this step, or None if none does."""
        failed = np.zeros(flying.shape, dtype=bool)
        if self.random:
            failed |= self.rng.random(flying.shape) < self.p[:, None]  # drawn every step
        if self.drones.size:
            due = (world.t[:, None] + 1) == self.steps  # (B, scheduled): this step is theirs
            failed[:, self.drones] |= due
        failed &= flying
        return failed if failed.any() else None


class WorldDynamics:
    """The options that are on, each with its own random stream (see the module docstring)."""

    def __init__(self, cfg: WorldConfig, n_worlds: int) -> None:
        d = cfg.episode_draws
        motion, wind, failures = (
            (False, False, False)
            if d is None
            else (d.targets_motion is not None, d.wind is not None, d.failures is not None)
        )
        on = cfg.targets_motion.enabled or motion
        self.motion = TargetMotion(cfg, n_worlds, motion) if on else None
        self.wind = Wind(cfg, n_worlds, wind) if cfg.wind.enabled or wind else None
        on = cfg.failures.enabled or failures
        self.failures = Failures(cfg, n_worlds, failures) if on else None
        self.drawn = (motion, wind, failures)
        """Which of motion, wind and failures ``world.episode_draws`` draws."""

    def seed(self, events: np.random.SeedSequence) -> None:
        """Seed every option from the world's ``events`` sequence (one child each)."""
        motion, wind, failures = events.spawn(3)
        for part, seq in ((self.motion, motion), (self.wind, wind), (self.failures, failures)):
            if part is not None:
                part.seed(seq)

    def step(
        self, world: BatchedSearchWorld, live: np.ndarray, looking: np.ndarray
    ) -> np.ndarray | None:
        """Move the targets and fail drones, after the drones' move and before the camera.

        Returns (B, N) the drones among ``looking`` that failed on this step (now
        inoperative and marked in ``world.failed``), or None if none did.
        """
        if self.motion is not None:
            self.motion.step(world, live)
        if self.failures is None:
            return None
        failed = self.failures.draw(world, looking)
        if failed is not None:
            world.operative &= ~failed
            world.failed |= failed
            world.speed[failed] = 0.0
        return failed

    def reset(self, world: BatchedSearchWorld, idx: np.ndarray) -> None:
        """Start the worlds ``idx`` (after the core placed drones and targets).

        The worlds' drawn options (``world.draws``, drawn by the core first) are taken in.
        """
        draws = world.draws
        if draws is not None:
            parts = (self.motion, self.wind, self.failures)
            for part, drawn in zip(parts, self.drawn, strict=True):
                if drawn and part is not None:
                    part.take(draws, idx)
        world.failed[idx] = False
        world.failures[idx] = 0
        if self.motion is not None:
            self.motion.reset(world, idx)
        if self.wind is not None:
            self.wind.reset(world, idx)
