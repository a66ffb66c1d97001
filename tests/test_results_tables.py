"""The goal-2 tables of docs/REPRODUCTION.md are what their command prints from the
committed summaries (``docs/goal2/table.py``): a row edited by hand, or a summary changed
without its table, fails here."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
TABLE = ROOT / "docs" / "goal2" / "table.py"
SAMPLED = ROOT / "docs" / "goal2" / "sampled.py"
STAGNATION_200 = [
    "--extra",
    "3=docs/issue9_tail/issue9_stagnation_steps.csv",
    "--where",
    "world.observation.stagnation_steps=200",
]
COMMANDS = {
    "fast.yaml, team size": [
        "docs/goal2/fast/fig7_team_size.csv",
        "world.n_drones",
        *STAGNATION_200,
    ],
    "fast.yaml, targets": ["docs/goal2/fast/fig8_targets.csv", "world.n_targets", *STAGNATION_200],
    "fence in training (penalty 50), team size": [
        "docs/goal2/crash_lock/fence50_goal2.csv",
        "docs/goal2/crash_lock/train_fence_penalty.csv",
        "world.n_drones",
        "--where",
        "world.n_targets=3",
    ],
    "fence in training (penalty 50), targets": [
        "docs/goal2/crash_lock/fence50_goal2.csv",
        "world.n_targets",
        "--where",
        "world.n_drones=3",
        "--extra",
        "3=docs/goal2/crash_lock/train_fence_penalty.csv",
    ],
    "learning rate warm-up, 2 drones, 20 seeds": [
        "docs/goal2/crash_lock/lr_warmup.csv",
        "learner.learning_rate_warmup_fraction",
        "--seeds",
        *[str(s) for s in range(20)],
    ],
    "learning rate warm-up, 3 x 3, 5 seeds": [
        "docs/goal2/crash_lock/lr_warmup_3x3.csv",
        "learner.learning_rate_warmup_fraction",
        "--seeds",
        *[str(s) for s in range(5)],
    ],
    "goal 1, one seed at a time": [
        "docs/issue9_tail/goal1_alone.csv",
        "train.total_steps",
        "--seeds",
        *[str(s) for s in range(5)],
    ],
    "128 worlds x 16-step rollouts, 3 x 3": [
        "docs/issue9_tail/issue9_worlds128.csv",
        "train.n_worlds",
        "--seeds",
        *[str(s) for s in range(5)],
    ],
    "the stagnation count wrapped round, team size": [
        "docs/goal2/stagnation_wrap/stagnation_wrap.csv",
        "world.n_drones",
        "--seeds",
        "0",
        "1",
        "2",
    ],
    "the stagnation count wrapped round, 3 x 3": [
        "docs/goal2/stagnation_wrap/stagnation_wrap.csv",
        "world.n_drones",
        "--where",
        "world.n_drones=3",
        "--seeds",
        *[str(s) for s in range(5)],
    ],
    "a budget that grows with the team, 4-6 drones": [
        "docs/goal2/team_budget/team_budget.csv",
        "world.n_drones",
    ],
    "a budget that grows with the team, 4-6 drones, sampled": [
        "docs/goal2/team_budget/team_budget_sampled.csv",
        "world.n_drones",
    ],
    "a budget that grows with the team, 4-6 drones, 5 seeds": [
        "docs/goal2/team_budget/team_budget.csv",
        "world.n_drones",
        "--seeds",
        *[str(s) for s in range(5)],
    ],
    "today's fast.yaml, team size (Fig. 7)": [
        "docs/goal2/team_budget/team_budget.csv",
        "world.n_drones",
        "--extra",
        "2=docs/goal2/crash_lock/lr_warmup.csv",
        "--extra",
        "3=docs/goal2/crash_lock/lr_warmup_3x3.csv",
    ],
    "fast.yaml at 6 M for every team size (the ramp), team size": [
        "docs/goal2/crash_lock/lr_warmup_goal2.csv",
        "world.n_drones",
        "--where",
        "world.n_targets=3",
        "--extra",
        "2=docs/goal2/crash_lock/lr_warmup.csv",
        "--extra",
        "3=docs/goal2/crash_lock/lr_warmup_3x3.csv",
    ],
    "today's fast.yaml (the ramp), targets": [
        "docs/goal2/crash_lock/lr_warmup_goal2.csv",
        "world.n_targets",
        "--where",
        "world.n_drones=3",
        "--extra",
        "3=docs/goal2/crash_lock/lr_warmup_3x3.csv",
    ],
    "today's fast.yaml (the ramp), team size, sampled": [
        "docs/goal2/crash_lock/lr_warmup_goal2_sampled.csv",
        "world.n_drones",
        "--where",
        "world.n_targets=3",
        "--extra",
        "2=docs/goal2/crash_lock/lr_warmup_sampled.csv",
        "--extra",
        "3=docs/goal2/crash_lock/lr_warmup_3x3_sampled.csv",
    ],
    "today's fast.yaml (the ramp), targets, sampled": [
        "docs/goal2/crash_lock/lr_warmup_goal2_sampled.csv",
        "world.n_targets",
        "--where",
        "world.n_drones=3",
        "--extra",
        "3=docs/goal2/crash_lock/lr_warmup_3x3_sampled.csv",
    ],
}
ROWS = {
    "learning rate warm-up, 2 drones, 20 seeds": 1,
    "learning rate warm-up, 3 x 3, 5 seeds": 1,
    "goal 1, one seed at a time": 1,
    "128 worlds x 16-step rollouts, 3 x 3": 1,
    "the stagnation count wrapped round, team size": 5,
    "the stagnation count wrapped round, 3 x 3": 1,
    "a budget that grows with the team, 4-6 drones": 3,
    "a budget that grows with the team, 4-6 drones, sampled": 3,
    "a budget that grows with the team, 4-6 drones, 5 seeds": 3,
}
"""Rows of a table other than the five grid points of goal 2."""


@pytest.mark.parametrize("name", list(COMMANDS))
def test_a_goal2_table_in_the_docs_is_what_its_command_prints(name: str) -> None:
    args = COMMANDS[name]
    out = subprocess.run(
        [sys.executable, str(TABLE), *args], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout
    rows = out.splitlines()[2:]  # below the header and its rule
    assert len(rows) == ROWS.get(name, 5), out
    doc = (ROOT / "docs" / "REPRODUCTION.md").read_text()
    for line in rows:
        assert line in doc, f"not in docs/REPRODUCTION.md: {line}"


def _trial(sweep: Path, trial_id: str, greedy: float, sampled: float | None) -> None:
    """A finished trial folder: its result (greedy) and, if given, its sampled evaluation."""
    folder = sweep / "trials" / trial_id
    (folder / "run").mkdir(parents=True)
    policies = {
        "learned": {"team_return": {"mean": greedy}, "success_rate": 0.9, "crashes_per_episode": 0},
        "sweep": {"team_return": {"mean": 2665.9}, "success_rate": 1.0, "crashes_per_episode": 0},
    }
    result = {
        "trial_id": trial_id,
        "params": {"world.n_drones": 5},
        "seed": 0,
        "status": "ok",
        "train_wall_time_s": 400.0,
        "eval": policies,
    }
    (folder / "result.json").write_text(json.dumps(result))
    if sampled is not None:
        (folder / "run" / "eval_sampled").mkdir()
        evaluation = {
            "deterministic": False,
            "policies": {
                "learned": {
                    "team_return": {"mean": sampled},
                    "success_rate": 1.0,
                    "crashes_per_episode": 0,
                }
            },
        }
        (folder / "run" / "eval_sampled" / "eval.json").write_text(json.dumps(evaluation))


def test_the_sampled_summary_takes_the_learned_columns_from_the_sampled_evaluation(
    tmp_path: Path,
) -> None:
    sweep = tmp_path / "sweep"
    (sweep / "trials").mkdir(parents=True)
    (sweep / "summary.json").write_text(json.dumps({"grid": ["world.n_drones"]}))
    _trial(sweep, "n_drones=5__seed=0", greedy=2554.6, sampled=2649.2)
    _trial(sweep, "n_drones=5__seed=1", greedy=2600.0, sampled=None)
    out = tmp_path / "sampled.csv"
    done = subprocess.run(
        [sys.executable, str(SAMPLED), str(sweep), "--out", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    assert "n_drones=5__seed=1: no run/eval_sampled/eval.json, left out" in done.stderr
    with out.open(newline="") as fh:
        (row,) = list(csv.DictReader(fh))
    assert row["trial_id"] == "n_drones=5__seed=0"
    assert float(row["eval.learned.team_return.mean"]) == 2649.2
    assert float(row["eval.learned.success_rate"]) == 1.0
    assert float(row["eval.sweep.team_return.mean"]) == 2665.9  # the same episodes' reference
    assert row["world.n_drones"] == "5"
    table = subprocess.run(
        [sys.executable, str(TABLE), str(out), "world.n_drones", "--seeds", "0"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert "| n_drones | seeds | sampled per seed |" in table
    assert "| 5 | 1 | 2649.2 |" in table
    # a greedy source beside it (another seed) is refused: one table, one kind of return
    greedy = tmp_path / "greedy.csv"
    with greedy.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=[k for k in row if k != "eval.learned.sampled"])
        writer.writeheader()
        writer.writerow({**{k: v for k, v in row.items() if k in writer.fieldnames}, "seed": 1})
    mixed = subprocess.run(
        [sys.executable, str(TABLE), str(out), str(greedy), "world.n_drones", "--seeds", "0", "1"],
        capture_output=True,
        text=True,
    )
    assert mixed.returncode != 0
    assert "mix greedy and sampled" in mixed.stderr


def test_the_sampled_summary_refuses_a_greedy_evaluation(tmp_path: Path) -> None:
    sweep = tmp_path / "sweep"
    (sweep / "trials").mkdir(parents=True)
    (sweep / "summary.json").write_text(json.dumps({"grid": ["world.n_drones"]}))
    _trial(sweep, "n_drones=5__seed=0", greedy=2554.6, sampled=2649.2)
    path = sweep / "trials" / "n_drones=5__seed=0" / "run" / "eval_sampled" / "eval.json"
    path.write_text(json.dumps({"deterministic": True, "policies": {"learned": {}}}))
    done = subprocess.run(
        [sys.executable, str(SAMPLED), str(sweep), "--out", str(tmp_path / "x.csv")],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert done.returncode != 0
    assert "is a greedy evaluation, not a sampled one" in done.stderr
