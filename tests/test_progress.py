"""Progress a person can read: a bar on a terminal, a plain line every 5% in a file or a pipe."""

from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

from dronesearch.experiment.progress import Progress

ROOT = Path(__file__).resolve().parents[1]


class FakeClock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


class Terminal(io.StringIO):
    """A stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def _count_to(progress: Progress, total: int, step: int, clock: FakeClock) -> None:
    for n in range(step, total + step, step):
        clock.now += 1.0
        progress.update_to(n, f"team return {n / 10:.1f}, 100 world-steps/s")
    progress.close()


def test_a_file_gets_a_plain_line_every_5_percent_and_at_the_end():
    out, clock = io.StringIO(), FakeClock()
    progress = Progress(10_000, unit="world-step", desc="fast", file=out, clock=clock)
    _count_to(progress, 10_000, 64, clock)
    text = out.getvalue()
    lines = text.splitlines()
    assert "\r" not in text
    assert 18 <= len(lines) <= 21, lines
    assert lines[0].startswith("fast:   5% 512/10,000 world-steps, team return 51.2, ")
    assert "100 world-steps/s, elapsed 00:08, left " in lines[0]
    assert lines[-1].startswith("fast: 100% 10,000/10,000 world-steps,")
    assert "left" not in lines[-1]  # nothing left at the end
    progress.close()  # a second close prints nothing more
    assert out.getvalue() == text


def test_an_interrupted_count_ends_with_a_line_where_it_stopped():
    out, clock = io.StringIO(), FakeClock()
    progress = Progress(1000, initial=300, unit="trial", desc="study", file=out, clock=clock)
    progress.update_to(310)  # not yet 5% further (350)
    assert out.getvalue() == ""
    progress.close()
    assert out.getvalue().splitlines() == [
        "study:  31% 310/1,000 trials, elapsed 00:00, left 00:00"
    ]


def test_a_terminal_gets_the_tqdm_bar():
    out, clock = Terminal(), FakeClock()
    progress = Progress(1000, unit="world-step", desc="fast", file=out, clock=clock, mininterval=0)
    _count_to(progress, 1000, 100, clock)
    assert "\r" in out.getvalue() and "|" in out.getvalue()


def test_disabled_shows_nothing():
    for out in (io.StringIO(), Terminal()):
        progress = Progress(100, unit="s", desc="x", file=out, enabled=False)
        _count_to(progress, 100, 1, FakeClock())
        assert out.getvalue() == "" and not progress.shown


def test_training_into_a_pipe_writes_plain_lines(tmp_path: Path):
    """A real (tiny) training run with its output captured, as `make demo | tee log` does."""
    proc = subprocess.run(
        [sys.executable, "-m", "dronesearch", "train", "smoke", "--out", str(tmp_path),
         "--set", "train.total_steps=960", "--set", "train.final_eval_episodes=0"],
        cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(ROOT)},
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "\r" not in proc.stderr + proc.stdout
    progress = [line for line in proc.stderr.splitlines() if line.startswith("smoke: ")]
    assert 2 <= len(progress) <= 25, proc.stderr
    assert progress[-1].startswith("smoke: 100% 960/960 world-steps, team return ")
    assert "world-steps/s, elapsed " in progress[-1]
