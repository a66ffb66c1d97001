"""Argument types shared by the commands: bounded, finite numbers with one-line errors.

argparse turns an ``ArgumentTypeError`` into a usage message and exit status 2, so a bad
number never reaches the work (``render --scale 1e9``, ``bench --seconds nan``, a negative
seed) and never becomes a traceback.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from pathlib import Path

MAX_SEED = 2**32 - 1
"""numpy's seed sequences take any non-negative integer; SB3 and torch want 32 bits."""


def bounded_int(low: int, high: int) -> Callable[[str], int]:
    """An argparse type: a whole number in ``[low, high]``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be in [{low}, {high}], got {value}")
        return value

    return parse


def bounded_float(low: float, high: float) -> Callable[[str], float]:
    """An argparse type: a finite number in ``[low, high]``."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not math.isfinite(value) or not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be a number in [{low}, {high}], got {text}")
        return value

    return parse


positive_int = bounded_int(1, 10**9)
"""A whole number >= 1 (counts of episodes, steps, windows)."""
seed_int = bounded_int(0, MAX_SEED)
"""A seed: a whole number in [0, 2**32 - 1]."""


def output_file(text: str) -> Path:
    """An argparse type: a file to write (not an existing folder), checked before the work."""
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a folder; give a file name")
    return path


def output_folder(text: str) -> Path:
    """An argparse type: a folder to write into (not an existing file)."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a file; give a folder")
    return path


def add_backend_args(parser: argparse.ArgumentParser, unit: str) -> None:
    """``--backend``, ``--workers`` and ``--address``: where ``unit`` (trials, workers) run.

    One definition for ``dronesearch sweep`` and ``dronesearch tune``, which run their
    trials through the same backends (``sweeps.backends``).
    """
    from dronesearch.sweeps.backends import BACKENDS  # lazy: keeps this module import-light

    parser.add_argument(
        "--backend",
        choices=BACKENDS,
        default="local",
        help=f"where {unit} run: local processes (default), ray (a local Ray instance or "
        "--address), or serial (in this process, one at a time, for debugging)",
    )
    parser.add_argument(
        "--workers",
        type=bounded_int(1, 1024),
        default=None,
        help=f"{unit} in parallel on this machine, or the CPUs of a local Ray instance "
        "(default: the number of cores)",
    )
    parser.add_argument(
        "--address",
        type=ray_address,
        default=None,
        help="Ray cluster address: auto, HOST:PORT or ray://HOST:PORT, e.g. ray://head:10001 "
        "(default: start a local Ray)",
    )


def ray_address(text: str) -> str:
    """An argparse type: a Ray address (``sweeps.backends.check_address``), checked at once."""
    from dronesearch.experiment.errors import UserError
    from dronesearch.sweeps.backends import check_address  # lazy, as in add_backend_args

    try:
        return check_address(text)
    except UserError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix("--address ")) from None
