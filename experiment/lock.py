"""One writer per folder: an exclusive lock on a run, sweep or study folder.

The lock is ``fcntl.flock`` on ``FOLDER/.lock``, held for as long as the writing process
lives. The operating system releases it when that process ends in any way (exit, crash,
``kill -9``), so a lock left by a dead process is simply taken over: there is no stale lock
to clean up and no race between checking and taking. The file records the holder (pid,
host, since when) so that a second writer can say who has the folder.
"""

from __future__ import annotations

import datetime as dt
import fcntl
import json
import os
import socket
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from dronesearch.experiment.errors import UserError

LOCK_FILE = ".lock"


class FolderLockedError(UserError):
    """Another live process writes to this folder."""


@contextmanager
def folder_lock(folder: Path, what: str = "folder") -> Iterator[None]:
    """Hold the exclusive lock of ``folder`` (created if needed) for the ``with`` block.

    Raises ``FolderLockedError`` (exit status 2) naming the holder if another process has it.
    """
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd = os.open(folder / LOCK_FILE, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as exc:
        raise UserError(f"cannot lock {folder}: {exc.strerror or exc}") from None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise FolderLockedError(
                f"{folder}: this {what} is in use by {_holder(fd)}; wait for it to finish or "
                "stop it (a lock held by a process that has died is taken over by itself)"
            ) from None
        _record_holder(fd)
        yield
    finally:
        os.close(fd)  # closing the descriptor releases the lock


def _record_holder(fd: int) -> None:
    """Write who holds the lock (best effort: the lock itself is the flock, not the text)."""
    since = dt.datetime.now(dt.timezone.utc).replace(microsecond=0).isoformat()
    text = json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "since": since})
    try:
        os.ftruncate(fd, 0)
        os.pwrite(fd, (text + "\n").encode(), 0)
    except OSError:
        pass


def _holder(fd: int) -> str:
    """The holder recorded in the lock file, as words."""
    try:
        info = json.loads(os.pread(fd, 4096, 0).decode() or "{}")
    except (OSError, ValueError):
        info = {}
    if not isinstance(info, dict) or "pid" not in info:
        return "another process"
    return f"process {info['pid']} on {info.get('host', '?')} since {info.get('since', '?')}"
