"""The timing harness every benchmark suite shares: options, best-of-N rates, the machine.

A suite is a function ``run(options: BenchOptions) -> list[dict]``: one dict per
measurement, with any keys; ``format_table`` prints the union of the keys as columns. Each
figure is the best of ``repeat`` timings of at least ``seconds`` each: other processes on the
machine lower it (``machine()`` records the load average beside the results).
"""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

DEFAULT_WORLDS = (1, 64, 1024, 4096)


@dataclass(frozen=True)
class BenchOptions:
    """What every suite gets from the command line."""

    seconds: float = 0.25
    """Minimum duration of one timing, seconds."""
    repeat: int = 5
    """Timings per figure; the best is reported (short timings, many of them: the best one
    is the least disturbed by other processes)."""
    worlds: tuple[int, ...] = DEFAULT_WORLDS
    """Numbers of parallel worlds B to measure."""
    seed: int = 0
    """Seed of the worlds and of the pre-drawn actions."""
    threads: tuple[int, ...] = (1,)
    """Torch thread counts to time the learners at (``--suite train``; the world is numpy)."""


def best_rate(
    step: Callable[[int], object], units_per_call: float, opts: BenchOptions
) -> tuple[float, float]:
    """Best of ``opts.repeat`` rates (units per second) of calling ``step(i)`` for i = 0, 1, ...

    Each timing calls ``step`` in chunks until at least ``opts.seconds`` have passed. Returns
    the best rate per wall-clock second and per second of this process's CPU time (the
    second is less disturbed by other processes on a busy machine).
    """
    best_wall = best_cpu = 0.0
    i = 0
    for _ in range(opts.repeat):
        calls, start, cpu_start = 0, time.perf_counter(), time.process_time()
        elapsed = 0.0
        chunk = 1
        while elapsed < opts.seconds:
            for _ in range(chunk):
                step(i)
                i += 1
            calls += chunk
            chunk = min(chunk * 2, 256)
            elapsed = time.perf_counter() - start
        cpu = max(time.process_time() - cpu_start, 1e-9)
        best_wall = max(best_wall, calls * units_per_call / elapsed)
        best_cpu = max(best_cpu, calls * units_per_call / cpu)
    return best_wall, best_cpu


def machine() -> dict[str, Any]:
    """What the figures depend on: CPUs, load, versions."""
    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    return {
        "cpus": os.cpu_count(),
        "cpu": platform.processor() or platform.machine(),
        "load_avg_1_5_15": [round(x, 2) for x in load],
        "python": platform.python_version(),
        "numpy": np.__version__,
    }


def format_table(rows: list[dict[str, Any]]) -> str:
    """Rows as an aligned text table; numbers get thousands separators."""
    cols: list[str] = []
    for row in rows:
        cols += [k for k in row if k not in cols]

    def cell(v: Any) -> str:
        if isinstance(v, bool) or v is None:
            return "" if v is None else str(v)
        if isinstance(v, int):
            return f"{v:,}"
        if isinstance(v, float):
            return f"{v:,.3g}" if abs(v) < 1000 else f"{v:,.0f}"
        return str(v)

    cells = [[cell(row.get(c)) for c in cols] for row in rows]
    widths = [max(len(c), *(len(r[i]) for r in cells)) for i, c in enumerate(cols)]
    lines = ["  ".join(c.ljust(w) for c, w in zip(cols, widths, strict=True))]
    lines += ["  ".join(v.rjust(w) for v, w in zip(r, widths, strict=True)) for r in cells]
    return "\n".join(lines)
