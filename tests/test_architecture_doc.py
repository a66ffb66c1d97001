"""docs/ARCHITECTURE.md matches the tree: it names every module of every layer, and every
module it names exists.

The page is where a newcomer learns which file owns what; a module added without a row, or a
row left behind by a rename, would send them to the wrong place.
"""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LAYERS = ["envs", "agents", "experiment", "train", "eval", "bench", "sweeps", "cli"]
PAGE = (ROOT / "docs" / "ARCHITECTURE.md").read_text()


def modules(layer: str) -> set[str]:
    return {p.name for p in (ROOT / layer).glob("*.py") if p.name != "__init__.py"}


def test_the_page_names_every_module_of_every_layer():
    missing = {layer: sorted(m for m in modules(layer) if f"`{m}`" not in PAGE) for layer in LAYERS}
    assert not any(missing.values()), f"modules without a row in ARCHITECTURE.md: {missing}"


def test_every_module_the_page_names_exists():
    every = set().union(*(modules(layer) for layer in LAYERS))
    named = set(re.findall(r"`(\w+\.py)`", PAGE))
    assert named <= every, f"ARCHITECTURE.md names modules that do not exist: {named - every}"
