"""Errors that the CLI reports as a clear message (no traceback), and how a run stops early.

``UserError`` (bad input: a config, a path, a flag) becomes exit status 2. Importable without
torch, so the thin CLIs can catch them cheaply.
"""

from __future__ import annotations

import signal
from pathlib import Path

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
"""Ctrl-C, ``kill`` and a closed terminal all stop a run or a sweep the same way."""


class UserError(Exception):
    """Bad input from the user: a config, a path, a flag. The message says what and how to fix."""


class ConfigError(UserError):
    """A config file or override that does not validate; the message names each key path."""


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
