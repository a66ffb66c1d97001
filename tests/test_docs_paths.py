"""Every config, sweep and script the README and docs/ tell a user to run is in the repo.

A renamed or removed file would otherwise leave a command in the docs that fails for the
reader (a config kept under a new name, or a script moved to scripts/). Every page under
docs/, at any depth, is read, the results pages under docs/results/ included.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
CONFIG = re.compile(
    r"(?<![\w/])(?:configs/)?((?:sweeps|ablations|variants|studies|worlds)(?:/[\w.-]+)+\.yaml)"
)
"""A config path as the docs write it, e.g. ``configs/sweeps/paper/fig7_team_size.yaml``."""
SCRIPT = re.compile(r"python ((?:scripts|docs)/[\w/.-]+\.py)")
"""A script the docs run: the analysis scripts are in scripts/ (one left under docs/ fails)."""


def _name(doc: Path) -> str:
    return str(doc.relative_to(ROOT))


@pytest.mark.parametrize("doc", DOCS, ids=_name)
def test_every_config_a_doc_names_exists(doc: Path) -> None:
    named = set(CONFIG.findall(doc.read_text()))
    missing = sorted(p for p in named if not (ROOT / "configs" / p).is_file())
    assert not missing, f"{_name(doc)} names configs that are not in configs/: {missing}"


@pytest.mark.parametrize("doc", DOCS, ids=_name)
def test_every_script_a_doc_runs_exists(doc: Path) -> None:
    named = set(SCRIPT.findall(doc.read_text()))
    missing = sorted(p for p in named if not (ROOT / p).is_file())
    assert not missing, f"{_name(doc)} runs scripts that are not in the repo: {missing}"


def test_the_patterns_find_a_nested_sweep_and_a_moved_script() -> None:
    # The checks can fail: a nested config path and a script path are both recognised.
    text = (
        "dronesearch sweep configs/sweeps/paper/fig7_team_size.yaml\n"
        "python scripts/sweep_table.py x\npython docs/goal2/table.py y\n"
        "runs/sweeps/fig7_team_size/trials/x.yaml"
    )
    assert CONFIG.findall(text) == ["sweeps/paper/fig7_team_size.yaml"]
    assert SCRIPT.findall(text) == ["scripts/sweep_table.py", "docs/goal2/table.py"]
    assert not (ROOT / "docs" / "goal2" / "table.py").is_file()
