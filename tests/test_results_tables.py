"""The goal-2 tables of docs/REPRODUCTION.md are what their command prints from the
committed summaries (``docs/goal2/table.py``): a row edited by hand, or a summary changed
without its table, fails here."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
TABLE = ROOT / "docs" / "goal2" / "table.py"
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
}
ROWS = {"learning rate warm-up, 2 drones, 20 seeds": 1, "learning rate warm-up, 3 x 3, 5 seeds": 1}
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
