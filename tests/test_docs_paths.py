"""Every config, sweep and script the README and docs/ tell a user to run is in the repo.

A renamed or removed file would otherwise leave a command in the docs that fails for the
reader (a config kept under a new name, as ablations/fast_no_warmup.yaml was).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
CONFIG = re.compile(r"(?:configs/)?((?:sweeps|ablations|variants|studies)/[\w.-]+\.yaml)")
SCRIPT = re.compile(r"python (docs/[\w/.-]+\.py)")


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.name)
def test_every_config_a_doc_names_exists(doc: Path) -> None:
    named = set(CONFIG.findall(doc.read_text()))
    missing = sorted(p for p in named if not (ROOT / "configs" / p).is_file())
    assert not missing, f"{doc.name} names configs that are not in configs/: {missing}"


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.name)
def test_every_script_a_doc_runs_exists(doc: Path) -> None:
    named = set(SCRIPT.findall(doc.read_text()))
    missing = sorted(p for p in named if not (ROOT / p).is_file())
    assert not missing, f"{doc.name} runs scripts that are not in the repo: {missing}"
