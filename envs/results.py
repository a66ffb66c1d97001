"""What one step of the batched core returns, and the per-episode statistics it reports."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

EPISODE_KEYS = (
    "team_return",
    "targets_found",
    "success",
    "steps",
    "crashes",
    "area_covered",
    "localisation_error_m",
    "failures",
    "localisation_error_end_m",
)


@dataclass(slots=True)
class StepResult:
    """What one batched step returns. B worlds, N drones, D observation features."""

    obs: np.ndarray
    """(B, N, D) observations after the step; worlds that just ended show their new episode."""
    final_obs: np.ndarray
    """(B, N, D) observations at the end of the step, before any automatic reset."""
    rewards: np.ndarray
    """(B, N) each drone's reward: the shared reward plus its individual reward (0 for a drone
    that was already inoperative)."""
    shared: np.ndarray
    """(B,) shared team reward of the step (target rewards)."""
    acted: np.ndarray
    """(B, N) drone was operative at the start of the step, so its transition counts."""
    crashed: np.ndarray
    """(B, N) drone crashed (left the area) on this step."""
    terminated: np.ndarray
    """(B,) all targets found or every drone inoperative."""
    truncated: np.ndarray
    """(B,) step limit reached (and not terminated)."""
    failed: np.ndarray | None = None
    """(B, N) drone failed in flight on this step (``world.failures``), or None if none did."""
    episodes: dict[str, np.ndarray] = field(default_factory=dict)
    """Statistics of the episodes that ended on this step, keyed by ``EPISODE_KEYS`` plus
    ``world`` (their world index) and ``drone_returns`` (E, N), and with
    ``world.episode_draws`` the values drawn for them (``envs.draws.DRAW_KEYS``); empty if
    none ended."""

    @property
    def done(self) -> np.ndarray:
        """(B,) the world's episode ended on this step."""
        return self.terminated | self.truncated

    @property
    def lost(self) -> np.ndarray:
        """(B, N) drone became inoperative on this step: it crashed or it failed."""
        return self.crashed if self.failed is None else self.crashed | self.failed


def episode_stats(world: Any, idx: np.ndarray) -> dict[str, np.ndarray]:
    """Statistics of the episodes of ``world``'s worlds ``idx`` so far (a ``BatchedSearchWorld``).

    Keyed by ``EPISODE_KEYS`` plus ``world`` (the indices) and ``drone_returns`` (E, N), and
    the drawn values of each drawn section (``envs.draws.DRAW_KEYS``) with ``episode_draws``.
    """
    found = world.found[idx]
    n_found = found.sum(axis=1)

    def mean_error(truth: np.ndarray) -> np.ndarray:
        """Mean distance of the found targets' estimates from ``truth`` (E, T, 2), m."""
        err = np.linalg.norm(world.estimates[idx] - truth, axis=-1).astype(np.float64)
        with np.errstate(invalid="ignore"):
            return np.where(n_found > 0, np.nansum(err, axis=1) / np.maximum(n_found, 1), np.nan)

    # The error at detection and against the true position at the end of the episode: the
    # same for static targets, apart for moving ones (``targets_at_detection``).
    loc_err_end = mean_error(world.targets[idx])
    at_detection = getattr(world, "targets_at_detection", None)
    loc_err = loc_err_end if at_detection is None else mean_error(at_detection[idx])
    covered = (
        world.coverage[idx].any(axis=1).mean(axis=1)
        if world.coverage is not None
        else np.full(idx.size, np.nan)
    )
    draws = getattr(world, "draws", None)
    return {
        "world": idx,
        "team_return": world.team_return[idx].copy(),
        "targets_found": n_found,
        "success": found.all(axis=1),
        "steps": world.t[idx].copy(),
        "crashes": world.crashes[idx].copy(),
        "area_covered": covered,
        "localisation_error_m": loc_err,
        "failures": world.failures[idx].copy(),
        "localisation_error_end_m": loc_err_end,
        "drone_returns": world.drone_returns[idx].copy(),
        **({} if draws is None else draws.stats(idx)),
    }
