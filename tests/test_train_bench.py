"""The ``train`` benchmark suite: shape and internal consistency of its figures (quick mode)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from dronesearch.agents.phases import PHASES
from dronesearch.bench import train_suite as bench
from dronesearch.bench.harness import DEFAULT_WORLDS, BenchOptions
from dronesearch.experiment.config import load_config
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


def row_keys(worlds: tuple[int, ...], teams: tuple[int, ...]) -> list[tuple[str, str, int, int]]:
    """(features, learner, drones, worlds) of every row, in the suite's order."""
    return [
        (f, lrn, n, b)
        for b in worlds
        for f in bench.FEATURE_SETS
        for n in teams
        for lrn in bench.learners_of(f)
    ]


def test_rows_are_consistent(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(bench, "TEAMS", (3, 5))  # 6 drones: the same code, more time
    rows = bench.run(QUICK)
    assert [(r["features"], r["learner"], r["drones"], r["worlds"]) for r in rows] == row_keys(
        (1, 2), (3, 5)
    )
    by = {(r["features"], r["learner"], r["drones"], r["worlds"]): r for r in rows}
    for (f, lrn, n, b), r in by.items():
        rate = r["world_steps_per_s"]
        assert rate > 0
        assert r["agent_transitions_per_s"] == pytest.approx(n * rate, abs=n)
        if lrn == "sb3_reference":
            assert "vs_reference" not in r and "act_us" not in r
            continue
        # the phases are the timing's own: they add up to its time per world-step, less the
        # loop's bookkeeping outside them
        split = sum(r[f"{p}_us"] for p in PHASES)
        assert 0.8 * 1e6 / (rate + 0.5) <= split <= 1e6 / (rate - 0.5) + 0.05
        assert all(r[f"{p}_us"] > 0 for p in PHASES)
        if f == "paper,time":
            low, high = ratio_of_rounded(rate, by[f, "sb3_reference", n, b]["world_steps_per_s"])
            assert low <= r["vs_reference"] <= high
        else:
            assert "vs_reference" not in r
        low, high = ratio_of_rounded(500 * 900, rate, digits=1, exact_a=True)
        assert low <= r["paper_budget_s"] <= high
        if n == 5:
            low, high = ratio_of_rounded(by[f, lrn, 3, b]["world_steps_per_s"], rate)
            assert low <= r["slowdown_vs_3"] <= high
        else:
            assert "slowdown_vs_3" not in r


def test_headline_rows_are_fast_yaml() -> None:
    world, learner = bench.headline(6)
    cfg = load_config(ROOT / "configs" / "fast.yaml")
    assert world == cfg.world.model_copy(update={"n_drones": 6})
    assert learner == cfg.learner


def fake_timers(
    monkeypatch: pytest.MonkeyPatch, seen: list[tuple[int, int, str, str]] | None = None
) -> None:
    """Replace the timers by ones that record what they time and take no time."""

    def fake(kind: str):
        def timer(world, learner, b: int, seed: int) -> bench.Timer:
            features = ",".join(world.observation.features)
            if seen is not None:
                batched = "reference" if kind == "reference" else str(learner.batched_team)
                seen.append((b, world.n_drones, features, batched))
            phases = None if kind == "reference" else dict.fromkeys(PHASES, 0.25)
            return lambda seconds: (1.0, 1.0, phases)

        return timer

    monkeypatch.setattr(bench, "reference_timer", fake("reference"))
    monkeypatch.setattr(bench, "independent_timer", fake("coordinator"))


def test_default_worlds_teams_and_features(monkeypatch: pytest.MonkeyPatch) -> None:
    seen: list[tuple[int, int, str, str]] = []
    fake_timers(monkeypatch, seen)
    bench.run(BenchOptions(worlds=DEFAULT_WORLDS))
    paper, fast = "paper,time", "paper,time,frontier,stagnation"
    assert seen == [
        row
        for b in (1, 16, 64)
        for row in (
            [(b, n, paper, kind) for n in (3, 5, 6) for kind in ("True", "False", "reference")]
            + [(b, n, fast, "True") for n in (3, 5, 6)]
        )
    ]


def test_cli_json(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    from dronesearch.cli.bench import main

    fake_timers(monkeypatch)
    assert main(["--suite", "train", "--json", "--quick"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["suite"] == "train"
    results = out["results"]
    assert [(r["features"], r["learner"], r["drones"], r["worlds"]) for r in results] == (
        row_keys((1, 4), (3, 5, 6))
    )
    batched = results[0]
    assert batched["world_steps_per_s"] == 1  # the fake: one world-step per second
    assert [batched[f"{p}_us"] for p in PHASES] == [250_000] * 4


def test_threads_time_every_row_at_each_count(monkeypatch: pytest.MonkeyPatch) -> None:
    import torch

    seen: list[int] = []

    def timer(world, learner, b: int, seed: int) -> bench.Timer:
        def run_for(seconds: float) -> bench.Timing:
            seen.append(torch.get_num_threads())  # the count in force while timing
            return 1.0, 1.0, None

        return run_for

    monkeypatch.setattr(bench, "reference_timer", timer)
    monkeypatch.setattr(bench, "independent_timer", timer)
    before = torch.get_num_threads()
    rows = bench.run(BenchOptions(seconds=0.01, repeat=1, worlds=(1,), threads=(1, 2)))
    per_count = len(row_keys((1,), bench.TEAMS))
    assert [r["threads"] for r in rows] == [1] * per_count + [2] * per_count
    assert seen == [1] * per_count + [2] * per_count
    assert torch.get_num_threads() == before  # put back


@pytest.mark.parametrize("bad", ["0", "1,x", "300"])
def test_cli_rejects_bad_threads(bad: str) -> None:
    from dronesearch.cli.bench import main

    with pytest.raises(UserError, match="--threads"):
        main(["--suite", "train", "--threads", bad])
