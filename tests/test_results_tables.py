"""The tables of docs/results/ are what their command prints from the committed summaries
(``scripts/sweep_table.py``): a row edited by hand, or a summary changed without its table,
fails here. Each case names the page, and the page must show the command itself."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
TABLE = ROOT / "scripts" / "sweep_table.py"
SAMPLED = ROOT / "scripts" / "sampled_summary.py"
RESULTS = "docs/results"
FIG5 = f"{RESULTS}/fig5-training"
FIG7 = f"{RESULTS}/fig7-team-size"
FIG8 = f"{RESULTS}/fig8-targets"
FIVE_SEEDS = ["--seeds", "0", "1", "2", "3", "4"]
THREE_SEEDS = ["--seeds", "0", "1", "2"]
FAST_FIG5 = f"../../fast.yaml={FIG5}/summary.csv"
WARMUP = "learner.learning_rate_warmup_fraction"
COMMANDS: dict[str, tuple[str, list[str], int]] = {
    "Fig. 5, greedy": ("fig5-training.md", [f"{FIG5}/summary.csv", WARMUP, *FIVE_SEEDS], 1),
    "Fig. 5, sampled": (
        "fig5-training.md",
        [f"{FIG5}/summary_sampled.csv", WARMUP, *FIVE_SEEDS],
        1,
    ),
    "Fig. 7, greedy": (
        "fig7-team-size.md",
        [
            f"{FIG7}/four_to_six_drones.csv",
            "world.n_drones",
            "--extra",
            f"2={FIG7}/two_drones.csv",
            "--extra",
            f"3={FIG5}/summary.csv",
        ],
        5,
    ),
    "Fig. 7, sampled": (
        "fig7-team-size.md",
        [
            f"{FIG7}/four_to_six_drones_sampled.csv",
            "world.n_drones",
            "--extra",
            f"2={FIG7}/two_drones_sampled.csv",
            "--extra",
            f"3={FIG5}/summary_sampled.csv",
        ],
        5,
    ),
    "Fig. 8, greedy": (
        "fig8-targets.md",
        [
            f"{FIG8}/summary.csv",
            "world.n_targets",
            "--where",
            "world.n_drones=3",
            "--extra",
            f"3={FIG5}/summary.csv",
        ],
        5,
    ),
    "Fig. 8, sampled": (
        "fig8-targets.md",
        [
            f"{FIG8}/summary_sampled.csv",
            "world.n_targets",
            "--where",
            "world.n_drones=3",
            "--extra",
            f"3={FIG5}/summary_sampled.csv",
        ],
        5,
    ),
    "what makes it learn": (
        "what-makes-it-learn.md",
        [f"{RESULTS}/what-makes-it-learn/summary.csv", "base", *THREE_SEEDS, "--extra", FAST_FIG5],
        7,
    ),
    "parameter sharing": (
        "parameter-sharing.md",
        [
            f"{RESULTS}/parameter-sharing/shared.csv",
            "learner.sharing",
            "--extra",
            f"independent={RESULTS}/parameter-sharing/independent.csv",
            "--where",
            "world.observation.stagnation_steps=200",
        ],
        2,
    ),
}
"""Table name -> (its page under docs/results/, the script's arguments, rows below the header)."""


def _page(name: str) -> str:
    return (ROOT / RESULTS / name).read_text(encoding="utf-8")


@pytest.mark.parametrize("name", list(COMMANDS))
def test_a_results_table_is_what_its_command_prints(name: str) -> None:
    page, args, n_rows = COMMANDS[name]
    out = subprocess.run(
        [sys.executable, str(TABLE), *args], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout
    lines = out.splitlines()
    assert len(lines) == n_rows + 2, out  # the header, its rule, the rows
    doc = _page(page)
    for line in lines:
        assert line in doc, f"not in docs/results/{page}: {line}"


@pytest.mark.parametrize("name", list(COMMANDS))
def test_a_results_page_shows_the_command_of_its_table(name: str) -> None:
    page, args, _ = COMMANDS[name]
    text = " ".join(_page(page).replace("\\\n", " ").split())
    assert f"python scripts/sweep_table.py {' '.join(args)}" in text, page


def test_an_edited_row_is_not_what_the_command_prints(tmp_path: Path) -> None:
    # The check above can fail: one figure changed in a committed summary changes its row.
    source = ROOT / FIG5 / "summary.csv"
    with source.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    rows[0]["eval.learned.team_return.mean"] = "2600.0"
    edited = tmp_path / "summary.csv"
    with edited.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    out = subprocess.run(
        [sys.executable, str(TABLE), str(edited), WARMUP, *FIVE_SEEDS],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    (row,) = out.splitlines()[2:]
    assert row.startswith("| 0.15 | 5 | 2600.0, ")
    assert row not in _page("fig5-training.md")


def test_the_table_reads_summaries_with_the_old_name_of_the_lawnmower(tmp_path: Path) -> None:
    # Committed summaries call the lawnmower baseline `sweep`; new ones `lawnmower`.
    source = ROOT / FIG5 / "summary.csv"
    with source.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    renamed = [{k.replace("eval.sweep.", "eval.lawnmower."): v for k, v in r.items()} for r in rows]
    new = tmp_path / "summary.csv"
    with new.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(renamed[0]))
        writer.writeheader()
        writer.writerows(renamed)
    outs = [
        subprocess.run(
            [sys.executable, str(TABLE), str(path), WARMUP, *FIVE_SEEDS],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        for path in (source, new)
    ]
    assert outs[0] == outs[1]
    assert "| 2665.9 | 99.4% |" in outs[0]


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
    # the same episodes' reference: a result with the old name `sweep` is read as lawnmower
    assert float(row["eval.lawnmower.team_return.mean"]) == 2665.9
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
