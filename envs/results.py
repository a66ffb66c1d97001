"""What one step of the batched core returns, and the per-episode statistics it reports."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

EPISODE_KEYS = (
    "team_return",
    "targets_found",
    "success",
    "steps",
    "crashes",
    "area_covered",
    "localisation_error_m",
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
    """(B, N) drone crashed on this step."""
    terminated: np.ndarray
    """(B,) all targets found or every drone inoperative."""
    truncated: np.ndarray
    """(B,) step limit reached (and not terminated)."""
    episodes: dict[str, np.ndarray] = field(default_factory=dict)
    """Statistics of the episodes that ended on this step, keyed by ``EPISODE_KEYS`` plus
    ``world`` (their world index) and ``drone_returns`` (E, N); empty if none ended."""

    @property
    def done(self) -> np.ndarray:
        """(B,) the world's episode ended on this step."""
        return self.terminated | self.truncated
