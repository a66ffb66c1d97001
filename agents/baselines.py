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
  (``world.targets_prior``; ``LawnmowerPolicy``'s ``prior_order``), where that finds sooner;
  with a prior drawn per episode (``world.episode_draws``), replanned per world and episode.

The two lawnmowers live in ``agents.lawnmower``.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from typing import Literal, TypeVar, get_args

import numpy as np
from pydantic import BeforeValidator

from dronesearch.agents.config import BaselinesConfig
from dronesearch.agents.lawnmower import EAST, NORTH, SOUTH, WEST, LawnmowerPolicy, paper_index
from dronesearch.agents.team import DronePolicy, ScriptedTeam
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import N_ACTIONS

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


def _rng(*keys: int) -> np.random.Generator:
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(list(keys))))


class RandomPolicy:
    """Uniform over the six actions, from its own seeded generator."""

    def __init__(self, world: WorldConfig, seed: int, drone: int) -> None:
        paper_index(world, "x")  # the same features requirement as the other baselines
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
        self.cols = [paper_index(world, name) for name, _ in self.WALLS]
        self.away = np.array([a for _, a in self.WALLS])

    def __call__(self, obs: np.ndarray, episode_start: np.ndarray) -> np.ndarray:
        """Random actions, overridden by the away-move where the nearest wall is too close."""
        actions = super().__call__(obs, episode_start)
        dist = obs[:, self.cols].astype(np.float64) * self.cap_m  # metres, capped
        nearest = np.argmin(dist, axis=1)
        # A tiny tolerance absorbs the float32 rounding of the observation.
        close = dist[np.arange(obs.shape[0]), nearest] < self.margin_m + 1e-4
        return np.where(close, self.away[nearest], actions)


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
