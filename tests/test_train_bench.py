"""The ``train`` benchmark suite: shape and internal consistency of its figures (quick mode)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from dronesearch.bench import train_suite as bench
from dronesearch.bench.harness import DEFAULT_WORLDS, BenchOptions
from dronesearch.experiment.errors import UserError

ROOT = Path(__file__).resolve().parent.parent
QUICK = BenchOptions(seconds=0.02, repeat=1, worlds=(1, 2))


def ratio_of_rounded(a: float, b: float, digits: int = 3, exact_a: bool = False) -> list[float]:
    """The interval a / b can take from the exact rates behind a and b (rounded to integers).

    The rows round rates to whole numbers but compute ratios from the exact ones, and round
    the ratio to ``digits``; on a loaded machine a B = 1 rate is a few dozen world-steps/s,
    where that moves the ratio by more than 1%. ``exact_a``: ``a`` is not a rounded rate.
    """
    da = 0.0 if exact_a else 0.5
    slack = 0.5 * 10**-digits + 1e-9
    return [(a - da) / (b + 0.5) - slack, (a + da) / (b - 0.5) + slack]


def test_rows_are_consistent() -> None:
    rows = bench.run(QUICK)
    assert [(r["learner"], r["drones"], r["worlds"]) for r in rows] == [
        (lrn, n, b) for b in (1, 2) for n in (3, 5) for lrn in bench.LEARNERS
    ]
    by = {(r["learner"], r["drones"], r["worlds"]): r for r in rows}
    for (lrn, n, b), r in by.items():
        rate = r["world_steps_per_s"]
        assert rate > 0
        assert r["agent_transitions_per_s"] == pytest.approx(n * rate, abs=n)
        if lrn == "sb3_reference":
            assert "vs_reference" not in r
            continue
        low, high = ratio_of_rounded(rate, by["sb3_reference", n, b]["world_steps_per_s"])
        assert low <= r["vs_reference"] <= high
        low, high = ratio_of_rounded(500 * 900, rate, digits=1, exact_a=True)
        assert low <= r["paper_budget_s"] <= high
        if n == 5:
            low, high = ratio_of_rounded(by[lrn, 3, b]["world_steps_per_s"], rate)
            assert low <= r["slowdown_vs_3"] <= high
        else:
            assert "slowdown_vs_3" not in r


def test_default_worlds_are_the_issue_s(monkeypatch: pytest.MonkeyPatch) -> None:
    seen: list[tuple[int, int, bool | None]] = []

    def fake(batched: bool | None):
        def timer(world, learner, b: int, seed: int) -> bench.Timer:
            seen.append((b, world.n_drones, learner.batched_team if batched is not None else None))
            return lambda seconds: (1.0, 1.0)

        return timer

    monkeypatch.setattr(bench, "reference_timer", fake(None))
    monkeypatch.setattr(bench, "independent_timer", fake(True))
    bench.run(BenchOptions(worlds=DEFAULT_WORLDS))
    assert seen == [
        (b, n, kind) for b in (1, 16, 64) for n in (3, 5) for kind in (True, False, None)
    ]


def test_cli_json() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "dronesearch", "bench", "--suite", "train", "--json", "--quick"],
        capture_output=True, text=True, cwd=ROOT, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["suite"] == "train"
    assert [(r["learner"], r["drones"], r["worlds"]) for r in out["results"]] == [
        (lrn, n, b) for b in (1, 4) for n in (3, 5) for lrn in bench.LEARNERS
    ]


def test_threads_time_every_row_at_each_count(monkeypatch: pytest.MonkeyPatch) -> None:
    import torch

    seen: list[int] = []

    def timer(world, learner, b: int, seed: int) -> bench.Timer:
        def run_for(seconds: float) -> tuple[float, float]:
            seen.append(torch.get_num_threads())  # the count in force while timing
            return 1.0, 1.0

        return run_for

    monkeypatch.setattr(bench, "reference_timer", timer)
    monkeypatch.setattr(bench, "independent_timer", timer)
    before = torch.get_num_threads()
    rows = bench.run(BenchOptions(seconds=0.01, repeat=1, worlds=(1,), threads=(1, 2)))
    assert [r["threads"] for r in rows] == [1] * 6 + [2] * 6
    assert seen == [1] * 6 + [2] * 6
    assert torch.get_num_threads() == before  # put back


@pytest.mark.parametrize("bad", ["0", "1,x", "300"])
def test_cli_rejects_bad_threads(bad: str) -> None:
    from dronesearch.cli.bench import main

    with pytest.raises(UserError, match="--threads"):
        main(["--suite", "train", "--threads", bad])
