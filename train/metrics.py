"""The team's TensorBoard scalars (``metrics.jsonl`` itself is ``experiment.rundir``'s).

``metrics.jsonl`` has one JSON object per finished training episode (in the order the worlds
finished them). Its line count is stored in every checkpoint, so a resumed run first cuts
the file back to that line and then appends exactly what the uninterrupted run would have.

TensorBoard gets ``team/...`` scalars per episode and ``time/...`` throughput per update,
all against x = world-steps (joint steps of all worlds), in ``RUN/tb``. Each drone's own SB3
scalars (``drone_{i}/train/...``, ``drone_{i}/rollout/...``) are written by its model's
logger into the coordinator's event file (``agents.coordinator``), whose ``SummaryWriter``
the team scalars share, so one TensorBoard run holds everything.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from dronesearch.envs.results import EPISODE_KEYS

METRIC_KEYS = EPISODE_KEYS
"""Episode statistics copied into each metrics line (those the coordinator reports)."""

TEAM_TAGS = {
    "team_return": "team/return",
    "targets_found": "team/targets_found",
    "success": "team/success",
    "steps": "team/steps",
    "crashes": "team/crashes",
}
"""TensorBoard tag of each per-episode team statistic."""


class TeamBoard:
    """TensorBoard writer of the team scalars (``team/...``, ``time/...``).

    :param writer: a ``SummaryWriter`` to share (the coordinator's), else one is opened in
        ``log_dir``.
    :param purge_step: on resume, hide every event a previous session logged at or after
        this step (those it logged after its last checkpoint), as ``SummaryWriter``'s own
        ``purge_step`` does; it must come first in the new event file.
    """

    def __init__(
        self, log_dir: Path, writer: Any | None = None, purge_step: int | None = None
    ) -> None:
        if writer is None:
            # Imported here: tensorboard's import is slow and not needed without logging.
            from torch.utils.tensorboard import SummaryWriter

            writer = SummaryWriter(str(log_dir))
        self._writer = writer
        from tensorboard.compat.proto.summary_pb2 import Summary  # tensorboard's: slow import

        self._summary = Summary
        if purge_step is not None:
            from tensorboard.compat.proto.event_pb2 import Event, SessionLog

            start = SessionLog(status=SessionLog.START)
            file_writer = writer.file_writer
            assert file_writer is not None, "SummaryWriter opens its file when built"
            file_writer.add_event(Event(step=purge_step, session_log=start))

    def episode(self, record: dict[str, Any], world_steps: int) -> None:
        """Scalars of one finished episode at x = ``world_steps``.

        One event holding every tag, where ``add_scalar`` writes one event per tag: the same
        scalars in TensorBoard at about a quarter of the cost (0.17-0.20 ms against 0.73 ms
        per episode here; ``fast.yaml`` ends 30 k episodes in its 6 M world-steps).
        """
        values = [
            self._summary.Value(tag=tag, simple_value=float(record[key]))
            for key, tag in TEAM_TAGS.items()
            if record.get(key) is not None
        ]
        file_writer = self._writer.file_writer  # SummaryWriter's own, open until close()
        assert file_writer is not None, "an episode logged after close()"
        if values:
            file_writer.add_summary(self._summary(value=values), world_steps)

    def throughput(
        self, world_steps_per_s: float, transitions_per_s: float, world_steps: int
    ) -> None:
        """Training speed over the last update."""
        self._writer.add_scalar("time/world_steps_per_s", world_steps_per_s, world_steps)
        self._writer.add_scalar("time/agent_transitions_per_s", transitions_per_s, world_steps)

    def flush(self) -> None:
        """Write pending events to disk."""
        self._writer.flush()

    def close(self) -> None:
        """Flush and close the event file."""
        self._writer.close()
