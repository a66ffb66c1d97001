"""Progress a person can read: a tqdm bar on a terminal, plain lines in a file or a pipe.

A bar redraws itself with carriage returns: on a terminal that is one line that moves; in a
log (``make demo 2>&1 | tee log``, a batch job's output file) it is hundreds of fragments
glued by carriage returns. So ``Progress`` draws tqdm's bar only when its stream is a terminal, and
otherwise prints one plain line every ``every`` of the total (5%: at most about 20 lines a
run) and one at the end, each with the same facts as the bar (the count, the caller's
postfix, e.g. the team return and world-steps/s, the elapsed and the remaining time).

Training (``train.run``) and studies (``sweeps.tune``) use it; the other commands print
plain lines already (one per policy evaluated, one per sweep trial).
"""

from __future__ import annotations

import math
import sys
import threading
import time
from collections.abc import Callable
from typing import Any, TextIO

from tqdm import tqdm

EVERY = 0.05
"""A plain line each time this fraction of the total is passed."""


def is_terminal(stream: TextIO) -> bool:
    """Whether ``stream`` is a terminal (a closed or odd stream counts as not one)."""
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


class Progress:
    """Counts up to ``total`` on ``file``: a bar on a terminal, else a line every 5%.

    ``update_to(n, postfix)`` sets the count (not an increment: callers know the total so
    far) and the text after it. ``enabled=False`` shows nothing at all. Thread-safe: a
    study's poller thread and its main thread both update it.
    """

    def __init__(
        self,
        total: int,
        *,
        unit: str,
        desc: str,
        initial: int = 0,
        enabled: bool = True,
        file: TextIO | None = None,
        every: float = EVERY,
        clock: Callable[[], float] = time.monotonic,
        **bar_options: Any,
    ) -> None:
        self.file = file if file is not None else sys.stderr
        self.total, self.unit, self.desc = max(int(total), 0), unit, desc
        self.initial = self.n = self.logged = min(int(initial), self.total)
        self.postfix = ""
        self.lines = enabled and not is_terminal(self.file)
        self.clock, self.start = clock, clock()
        self.step = max(1, math.ceil(self.total * every))
        self.next_line = self._next_after(self.n)
        self._lock = threading.Lock()
        self.bar: tqdm[Any] | None = None
        if enabled and not self.lines:
            self.bar = tqdm(
                total=self.total, initial=self.n, unit=unit, desc=desc, file=self.file,
                **bar_options,
            )  # fmt: skip

    @property
    def shown(self) -> bool:
        """Whether anything is drawn or printed (the bar is open, or lines are due)."""
        return self.bar is not None or self.lines

    def _next_after(self, n: int) -> int:
        """The next count at which a line is due (a multiple of the step, or the total)."""
        return min((n // self.step + 1) * self.step, self.total)

    def update_to(self, n: int, postfix: str = "") -> None:
        """Set the count to ``n`` (clipped to the total) and the text after it."""
        with self._lock:
            n = max(0, min(int(n), self.total))
            if self.bar is not None:
                self.bar.set_postfix_str(postfix, refresh=False)
                self.bar.update(n - int(self.bar.n))
                return
            self.n, self.postfix = n, postfix
            if self.lines and n >= self.next_line and n > self.logged:
                self._line()

    def close(self) -> None:
        """Close the bar, or print the last line (the end, or where an interruption left it)."""
        with self._lock:
            if self.bar is not None:
                self.bar.close()
                self.bar = None
            elif self.lines and self.n > self.logged:
                self._line()
            self.lines = False

    def _line(self) -> None:
        """One plain line: ``desc: 45% 2,025,000/4,500,000 world-steps, <postfix>, times``."""
        elapsed = self.clock() - self.start
        done = self.n - self.initial
        left = ""
        if done > 0 and self.n < self.total:
            left = f", left {tqdm.format_interval(elapsed * (self.total - self.n) / done)}"
        units = self.unit if self.unit.endswith("s") else f"{self.unit}s"
        share = 100.0 * self.n / self.total if self.total else 100.0
        extra = f", {self.postfix}" if self.postfix else ""
        print(
            f"{self.desc}: {share:3.0f}% {self.n:,}/{self.total:,} {units}{extra}, "
            f"elapsed {tqdm.format_interval(elapsed)}{left}",
            file=self.file,
            flush=True,
        )
        self.logged = self.n
        self.next_line = self._next_after(self.n)
