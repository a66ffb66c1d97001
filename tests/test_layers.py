"""The package's layers point one way: no import runs back up a layer, and no module cycles.

The order is written once, here; docs/ARCHITECTURE.md explains it. Every ``import`` in the
source counts, lazy and type-only ones included.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

LAYERS: list[set[str]] = [
    {"envs"},  # the world: batched core and its Gymnasium / PettingZoo / SB3 faces
    {"agents"},  # the learners: masked SB3 models, the lockstep coordinator, baselines
    {"experiment"},  # the composed config, the run-folder format, the errors
    {"train", "eval", "bench"},  # training runs, evaluation, benchmarks (not each other)
    {"sweeps"},  # grids of train-then-evaluate trials (a tuning command joins them)
    {"cli"},  # the commands
]
RANK = {pkg: rank for rank, layer in enumerate(LAYERS) for pkg in layer}


def _modules() -> dict[str, Path]:
    """Every module of the package, by dotted name."""
    mods: dict[str, Path] = {}
    for pkg in RANK:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            parts = path.relative_to(ROOT).with_suffix("").parts
            if parts[-1] == "__init__":
                parts = parts[:-1]
            mods[".".join(("dronesearch", *parts))] = path
    return mods


MODULES = _modules()


def _imports(name: str, path: Path) -> set[str]:
    """First-party modules ``name`` imports (``from pkg import mod`` resolved to ``pkg.mod``)."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for alias in node.names:
                sub = f"{node.module}.{alias.name}"
                found.add(sub if sub in MODULES else node.module)
    return {m for m in found if m.startswith("dronesearch.") and m != name}


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def _package(module: str) -> str:
    return module.split(".")[1]


DATA = {"configs"}
"""Linked folders that are package data, not code (the built-in configs): no layer, no module."""


def test_every_folder_of_the_package_has_a_layer():
    linked = {p.name for p in (ROOT / "dronesearch").iterdir() if p.is_symlink()}
    assert linked - DATA == set(RANK)
    assert not [py for d in DATA for py in (ROOT / "dronesearch" / d).rglob("*.py")]
    assert len(MODULES) > 40


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_point_down(module):
    own = _package(module)
    bad = [
        m
        for m in sorted(GRAPH[module])
        if _package(m) != own and RANK.get(_package(m), -1) >= RANK[own]
    ]
    assert not bad, f"{module} imports {bad}: up or sideways in {LAYERS}"


def test_no_import_cycles():
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(GRAPH.get(node, ())):
            if nxt not in MODULES:
                continue
            if state.get(nxt) == 1:
                cycle = [*stack[stack.index(nxt) :], nxt]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = 2

    for module in sorted(MODULES):
        if module not in state:
            visit(module)


def test_the_check_catches_an_upward_import(tmp_path):
    """The walker itself can fail: a world module that imports the CLI is caught."""
    fake = tmp_path / "fake.py"
    fake.write_text("import numpy\nfrom dronesearch.cli import main\n")
    found = _imports("dronesearch.envs.fake", fake)
    assert found == {"dronesearch.cli.main"}
    assert RANK[_package(next(iter(found)))] > RANK["envs"]
