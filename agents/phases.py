"""Where a training iteration's wall time goes: act, world, store, update.

``Coordinator`` keeps one ``PhaseClock`` and charges every interval of its loop to one
phase, so the split of an iteration is in plain sight (``dronesearch bench --suite train``
prints it per world-step):

* ``act``: the policies' forward on the last observations and the actions' submission;
* ``world``: the joint world's step and every drone view's slice of it (observations,
  rewards, dones, episode bookkeeping);
* ``store``: rewards scaled (and normalised), time-limit bootstraps, the rollout buffers'
  ``add``;
* ``update``: returns and advantages, every model's ``train()``, its finiteness check.

A lap is two ``time.perf_counter()`` calls, well under a microsecond, against milliseconds
per tick: the clock always runs.
"""

from __future__ import annotations

import time

__all__ = ["PHASES", "PhaseClock"]

PHASES = ("act", "world", "store", "update")
"""The phases of one training iteration, in loop order."""


class PhaseClock:
    """Seconds spent in each of ``PHASES`` since it was made or last reset."""

    def __init__(self) -> None:
        self.seconds = dict.fromkeys(PHASES, 0.0)

    def lap(self, phase: str, since: float) -> float:
        """Charge the time since ``since`` (a ``perf_counter`` reading) to ``phase``.

        Returns the reading it took, the start of the next lap.
        """
        now = time.perf_counter()
        self.seconds[phase] += now - since
        return now

    def reset(self) -> None:
        """Every phase back to zero."""
        self.seconds = dict.fromkeys(PHASES, 0.0)

    def snapshot(self) -> dict[str, float]:
        """A copy of the seconds per phase."""
        return dict(self.seconds)
