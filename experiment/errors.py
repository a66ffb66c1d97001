"""Errors that the CLI reports as a clear message (no traceback), and how a run stops early.

``UserError`` (bad input: a config, a path, a flag) becomes exit status 2. Importable without
torch, so the thin CLIs can catch them cheaply.
"""

from __future__ import annotations

import signal
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from types import FrameType

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
"""Ctrl-C, ``kill`` and a closed terminal all stop a run or a sweep the same way."""


def stop_status(signum: int = signal.SIGINT) -> int:
    """The exit status of a command stopped by ``signum``: 128 + its number.

    The convention shells, Slurm, Kubernetes and systemd read: SIGINT 130, SIGTERM 143,
    SIGHUP 129, so the status says which signal stopped the command.
    """
    return 128 + int(signum)


class StopSignal(KeyboardInterrupt):
    """A stop signal (``STOP_SIGNALS``) interrupted the command; ``signum`` says which.

    A ``KeyboardInterrupt``, so every path that cleans up on Ctrl-C cleans up on it too;
    picklable (a worker can return it to its driver).
    """

    def __init__(self, signum: int = signal.SIGINT) -> None:
        super().__init__(int(signum))
        self.signum = int(signum)


def signal_of(exc: BaseException) -> int:
    """The signal that ``exc`` (a ``KeyboardInterrupt``) stands for: its own, else SIGINT."""
    return int(getattr(exc, "signum", signal.SIGINT))


@contextmanager
def raise_on_stop_signals(before: Callable[[], None] | None = None) -> Iterator[None]:
    """Turn each stop signal into ``StopSignal(signum)`` (after calling ``before``).

    For the drivers of sweeps and studies; outside the main thread it does nothing (no
    signal can be handled there).
    """

    def handler(signum: int, frame: FrameType | None) -> None:
        if before is not None:
            before()
        raise StopSignal(signum)

    try:
        previous = {s: signal.signal(s, handler) for s in STOP_SIGNALS}
    except ValueError:  # not the main thread
        yield
        return
    try:
        yield
    finally:
        for s, old in previous.items():
            signal.signal(s, old)


class UserError(Exception):
    """Bad input from the user: a config, a path, a flag. The message says what and how to fix."""


class ConfigError(UserError):
    """A config file or override that does not validate; the message names each key path."""


class TrainingInterruptedError(Exception):
    """A stop signal stopped the run; ``checkpoint`` is where it can resume from (or None).

    ``signum``: the signal that stopped it (the CLI exits ``stop_status(signum)``).
    """

    def __init__(
        self, run_dir: Path, checkpoint: Path | None, saved: bool, signum: int = signal.SIGINT
    ) -> None:
        self.run_dir, self.checkpoint, self.saved = run_dir, checkpoint, saved
        self.signum = int(signum)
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
