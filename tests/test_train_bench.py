"""The ``train`` benchmark suite: shape and internal consistency of its figures (quick mode)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from dronesearch.bench import train_suite as bench
from dronesearch.bench.harness import DEFAULT_WORLDS, BenchOptions

ROOT = Path(__file__).resolve().parent.parent
QUICK = BenchOptions(seconds=0.02, repeat=1, worlds=(1, 2))


def test_rows_are_consistent() -> None:
    rows = bench.run(QUICK)
    assert [(r["learner"], r["worlds"]) for r in rows] == [
        ("independent", 1), ("sb3_reference", 1), ("independent", 2), ("sb3_reference", 2),
    ]  # fmt: skip
    for ind, ref in zip(rows[::2], rows[1::2], strict=True):
        for r in (ind, ref):
            assert r["drones"] == 3 and r["world_steps_per_s"] > 0
            assert r["agent_transitions_per_s"] == pytest.approx(3 * r["world_steps_per_s"], abs=3)
        assert ind["vs_reference"] == pytest.approx(
            ind["world_steps_per_s"] / ref["world_steps_per_s"], rel=0.01
        )
        assert ind["paper_budget_s"] == pytest.approx(
            500 * 900 / ind["world_steps_per_s"], rel=0.01
        )


def test_default_worlds_are_the_issue_s(monkeypatch: pytest.MonkeyPatch) -> None:
    seen: list[int] = []

    def fake_timer(world: object, learner: object, b: int, seed: int) -> bench.Timer:
        seen.append(b)
        return lambda seconds: (1.0, 1.0)

    monkeypatch.setattr(bench, "reference_timer", fake_timer)
    monkeypatch.setattr(bench, "independent_timer", fake_timer)
    bench.run(BenchOptions(worlds=DEFAULT_WORLDS))
    assert seen == [1, 1, 16, 16, 64, 64]


def test_cli_json() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "dronesearch", "bench", "--suite", "train", "--json", "--quick"],
        capture_output=True, text=True, cwd=ROOT, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["suite"] == "train"
    assert [(r["learner"], r["worlds"]) for r in out["results"]] == [
        ("independent", 1), ("sb3_reference", 1), ("independent", 4), ("sb3_reference", 4),
    ]  # fmt: skip
