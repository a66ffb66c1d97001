"""Atomic, rotating checkpoints of a training run.

A checkpoint is one pickle file ``checkpoints/ckpt_{world_steps:012d}.pkl`` holding the
coordinator's ``state_dict()`` (models with optimizers, worlds, RNG states) and the trainer's
loop state. It is written to a hidden temporary file in the same folder, flushed to disk and
only then renamed into place with ``os.replace`` (atomic on POSIX), so a crash or Ctrl-C
while writing never leaves a broken checkpoint under a checkpoint name: the latest complete
one stays the latest. Only the newest ``keep`` checkpoints are kept.
"""

from __future__ import annotations

import os
import pickle
import re
import tempfile
import warnings
from pathlib import Path
from typing import Any

from dronesearch.experiment.errors import UserError

FORMAT = 1
"""Version of the checkpoint layout; bump when the stored keys change."""
_NAME = re.compile(r"^ckpt_(\d{12})\.pkl$")


class CheckpointError(UserError):
    """No usable checkpoint (missing, unreadable or of another format)."""


def checkpoint_path(folder: Path, world_steps: int) -> Path:
    """Where the checkpoint taken at ``world_steps`` lives."""
    return folder / f"ckpt_{world_steps:012d}.pkl"


def list_checkpoints(folder: Path) -> list[Path]:
    """Complete checkpoints in ``folder``, oldest first (temporary files are ignored)."""
    if not folder.is_dir():
        return []
    found = [p for p in folder.iterdir() if _NAME.match(p.name)]
    return sorted(found, key=lambda p: p.name)


def remove_temporaries(folder: Path) -> list[Path]:
    """Delete temporary files a killed writer left in ``folder``; returns what was removed.

    Call it with the run's lock held: then no other writer can be in the middle of a write.
    """
    if not folder.is_dir():
        return []
    stale = [p for p in folder.iterdir() if p.name.startswith(".tmp-ckpt_")]
    for p in stale:
        p.unlink(missing_ok=True)
    return stale


def save_checkpoint(folder: Path, world_steps: int, state: dict[str, Any], keep: int) -> Path:
    """Write ``state`` atomically as the checkpoint of ``world_steps``; prune to ``keep``."""
    folder.mkdir(parents=True, exist_ok=True)
    final = checkpoint_path(folder, world_steps)
    fd, tmp_name = tempfile.mkstemp(prefix=".tmp-ckpt_", suffix=".pkl", dir=folder)
    tmp = Path(tmp_name)
    try:
        with os.fdopen(fd, "wb") as fh:
            _dump({"format": FORMAT, **state}, fh)
            fh.flush()
            os.fsync(fh.fileno())
        tmp.chmod(0o644)  # mkstemp makes it private; a checkpoint is an ordinary output
        os.replace(tmp, final)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    _fsync_dir(folder)
    for old in list_checkpoints(folder)[:-keep]:
        old.unlink(missing_ok=True)
    return final


def _dump(state: dict[str, Any], fh: Any) -> None:
    """Serialise (a separate function so tests can simulate a crash mid-write)."""
    pickle.dump(state, fh, protocol=pickle.HIGHEST_PROTOCOL)


def _fsync_dir(folder: Path) -> None:
    """Make the rename itself durable (best effort: not every filesystem allows it)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def load_checkpoint(path: Path) -> dict[str, Any]:
    """Read one checkpoint, raising ``CheckpointError`` if it is unreadable."""
    try:
        with path.open("rb") as fh:
            state = pickle.load(fh)
    except Exception as exc:  # garbage can fail unpickling in any way (ValueError, KeyError...)
        raise CheckpointError(f"checkpoint {path} is unreadable: {exc!r}") from None
    if not isinstance(state, dict) or state.get("format") != FORMAT:
        raise CheckpointError(f"checkpoint {path} is not a format-{FORMAT} dronesearch checkpoint")
    return state


def load_latest(folder: Path) -> tuple[Path, dict[str, Any]]:
    """The newest readable checkpoint in ``folder`` (falling back to older ones)."""
    candidates = list_checkpoints(folder)
    if not candidates:
        raise CheckpointError(f"no checkpoint in {folder}")
    errors = []
    for path in reversed(candidates):
        try:
            state = load_checkpoint(path)
        except CheckpointError as exc:
            errors.append(str(exc))
            continue
        if errors:
            warnings.warn(
                f"skipped {len(errors)} unreadable newer checkpoint(s); using {path.name}:\n  "
                + "\n  ".join(errors),
                stacklevel=2,
            )
        return path, state
    raise CheckpointError("no readable checkpoint:\n  " + "\n  ".join(errors))
