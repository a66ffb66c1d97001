"""How a training run can stop early (importable without torch, for the thin CLI)."""

from __future__ import annotations

from pathlib import Path

from dronesearch.errors import UserError


class TrainingInterruptedError(Exception):
    """Ctrl-C stopped the run; ``checkpoint`` is where it can resume from (or None)."""

    def __init__(self, run_dir: Path, checkpoint: Path | None, saved: bool) -> None:
        self.run_dir, self.checkpoint, self.saved = run_dir, checkpoint, saved
        if checkpoint is None:
            msg = f"interrupted before the first checkpoint; {run_dir} cannot be resumed"
        else:
            what = "saved a checkpoint" if saved else "kept the last checkpoint"
            msg = (
                f"interrupted: {what} ({checkpoint.name}).\n"
                f"Resume with: dronesearch train --resume {run_dir}"
            )
        super().__init__(msg)


class TrainingDivergedError(UserError):
    """A loss or an observation became NaN or infinite; the last good checkpoint is kept."""
