"""JSON records on disk: atomic JSON files and append-only JSON-lines logs.

The run folder (``experiment.rundir``) and the sweep folder keep every file through these,
so that a reader never sees half a file and a kill never leaves one that blocks a resume.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from dronesearch.experiment.errors import UserError


def jsonable(value: Any) -> Any:
    """``value`` ready for strict JSON.

    Numpy scalars and arrays become Python numbers and lists, NaN and infinities ``None``,
    paths strings.
    """
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [jsonable(v) for v in value]
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        return jsonable(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Path):
        return str(value)
    return value


def check_writable(folder: Path) -> None:
    """Create ``folder`` and prove it takes a file, before any long work writes into it."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".write-test.{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise UserError(f"cannot write into {folder}: {exc.strerror or exc}") from None


def write_json(path: Path, data: Any) -> None:
    """Write JSON via a temporary file and an atomic rename: readers never see half of it.

    The temporary name is unique per process, so two writers never share one.
    """
    tmp = path.with_name(f".tmp-{path.name}.{os.getpid()}")
    try:
        tmp.write_text(json.dumps(jsonable(data), indent=2) + "\n")
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def read_json(path: Path) -> dict[str, Any] | None:
    """A JSON object from ``path``, or ``None`` if it is missing or unreadable."""
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def read_jsonl(path: Path) -> list[dict[str, Any]]:
    """The JSON objects of a JSON-lines file, one per line (empty if there is no file).

    A last line cut short by a kill is skipped (training rewrites it on resume); a damaged
    line elsewhere is a ``UserError`` naming the file and line.
    """
    try:
        text = path.read_text()
    except FileNotFoundError:
        return []
    lines = text.splitlines()
    rows: list[dict[str, Any]] = []
    for n, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            if n == len(lines) and not text.endswith("\n"):
                break  # the line a kill cut short
            raise UserError(f"{path}:{n}: not a JSON metrics line") from None
        if isinstance(row, dict):
            rows.append(row)
    return rows


def _plain(value: Any) -> Any:
    """A JSON-ready Python scalar (numpy scalars and bools converted, NaN kept as null)."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        f = float(value)
        return f if math.isfinite(f) else None
    return value


class MetricsLog:
    """Append-only JSON-lines file of finished episodes, truncatable to a line count."""

    def __init__(self, path: Path, keep_lines: int | None = None) -> None:
        self.path = path
        self.lines = 0
        if keep_lines is None:
            self.path.write_text("")
        else:
            self._truncate(keep_lines)
        self._fh = self.path.open("a")

    def _truncate(self, keep_lines: int) -> None:
        """Keep the first ``keep_lines`` lines (those covered by the checkpoint)."""
        kept: list[str] = []
        if self.path.exists():
            with self.path.open() as fh:
                for line in fh:
                    if len(kept) == keep_lines:
                        break
                    kept.append(line)
        if len(kept) < keep_lines:
            raise UserError(
                f"{self.path} has {len(kept)} of the {keep_lines} episode lines the checkpoint "
                "covers: it was deleted or cut after the run stopped. Restore it (the run's "
                "metrics and plots need every line) or start a new run; nothing was changed."
            )
        self.path.write_text("".join(kept))
        self.lines = keep_lines

    def write(self, record: dict[str, Any]) -> None:
        """Append one episode record."""
        self._fh.write(json.dumps({k: _plain(v) for k, v in record.items()}) + "\n")
        self.lines += 1

    def flush(self) -> None:
        """Push written lines to the OS (done before every checkpoint)."""
        self._fh.flush()

    def close(self) -> None:
        """Flush and close the file."""
        self._fh.close()
