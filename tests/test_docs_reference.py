"""The generated reference pages: current, complete, and every config key documented.

``docs/reference/config.md`` and ``docs/reference/cli.md`` are written by
``scripts/config_reference.py`` and ``scripts/cli_reference.py`` and committed; a new field
or flag without a regenerated page fails here (run ``make docs`` to regenerate).
"""

from __future__ import annotations

import importlib.util
import sys
import types
import typing
from pathlib import Path
from types import ModuleType
from typing import Any, Literal

import pytest
from pydantic import BaseModel, Field

from dronesearch.experiment.config import ExperimentConfig
from dronesearch.experiment.schema import MergeAs
from dronesearch.sweeps.spec import SweepSpec
from dronesearch.sweeps.study_spec import StudySpec

ROOT = Path(__file__).resolve().parents[1]


def _script(name: str) -> ModuleType:
    """Import ``scripts/<name>.py`` (the scripts folder is not a package)."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses look their module up by name
    spec.loader.exec_module(module)
    return module


config_reference = _script("config_reference")


@pytest.fixture(scope="module")
def page() -> str:
    text: str = config_reference.render()
    return text


def test_the_committed_config_reference_is_current(page: str):
    committed = (ROOT / "docs" / "reference" / "config.md").read_text(encoding="utf-8")
    assert committed == page, (
        "docs/reference/config.md is stale: run `make docs` "
        "(or .venv/bin/python scripts/config_reference.py) and commit it"
    )


def test_the_committed_cli_reference_is_current():
    cli_reference = _script("cli_reference")
    committed = (ROOT / "docs" / "reference" / "cli.md").read_text(encoding="utf-8")
    assert committed == cli_reference.render(), (
        "docs/reference/cli.md is stale: run `make docs` "
        "(or .venv/bin/python scripts/cli_reference.py) and commit it"
    )


def _key_paths(model: type[BaseModel], prefix: str = "") -> list[str]:
    """Every key path under ``model``, walked here independently of the generator.

    A section (a model, optional or not) nests with ``.``, the items of a list of models
    with ``[].``, the values of a mapping of models with ``.<name>.``; a ``MergeAs``
    mapping (``train.world``) is one key.
    """
    out: list[str] = []
    for name, field in model.model_fields.items():
        path = prefix + name
        out.append(path)
        if any(isinstance(m, MergeAs) for m in field.metadata):
            continue
        for suffix, sub in _nested(field.annotation):
            out += _key_paths(sub, f"{path}{suffix}.")
    return out


def _nested(ann: Any, suffix: str = "") -> list[tuple[str, type[BaseModel]]]:
    if isinstance(ann, type) and issubclass(ann, BaseModel):
        return [(suffix, ann)]
    origin, args = typing.get_origin(ann), typing.get_args(ann)
    if origin in (typing.Union, types.UnionType, typing.Annotated):
        return [
            n
            for a in (args if origin is not typing.Annotated else args[:1])
            for n in _nested(a, suffix)
        ]
    if origin is list:
        return _nested(args[0], suffix + "[]")
    if origin is dict:
        return _nested(args[1], suffix + ".<name>")
    return []


@pytest.mark.parametrize("model", [ExperimentConfig, SweepSpec, StudySpec])
def test_every_key_of_every_model_has_a_row(model: type[BaseModel]):
    page = config_reference.render([k for k in config_reference.KINDS if k.model is model])
    paths = _key_paths(model)
    assert len(paths) > (100 if model is ExperimentConfig else 10)
    missing = [p for p in paths if f"| `{p}` |" not in page]
    assert not missing, f"keys missing from the config reference: {missing}"


def test_nested_sections_and_unions_are_walked():
    paths = _key_paths(ExperimentConfig) + _key_paths(StudySpec)
    for path in (
        "world.observation.features",
        "world.failures.scheduled[].drone",
        "learner.policy_kwargs.net_arch.pi",
        "space.<name>.choices",
    ):
        assert path in paths


def _row(page: str, path: str) -> str:
    return next(line for line in page.splitlines() if line.startswith(f"| `{path}` |"))


def test_a_row_gives_type_default_bounds_allowed_values_and_docstring(page: str):
    fov = _row(page, "world.camera.fov_deg")
    assert "`float`" in fov and "`60.0`" in fov and "> 0.0" in fov and "≤ 360.0" in fov
    assert "Horizontal field of view" in fov
    features = _row(page, "world.observation.features")
    assert '`["paper"]`' in features and "at least 1 item(s)" in features
    assert '`"frontier_bearing"`' in features and '`"wind"`' in features
    assert "keys: ≥ 1, ≤ 64" in _row(page, "train.total_steps_by_team_size")
    sweep = config_reference.render([config_reference.KINDS[1]])
    assert "*required*" in _row(sweep, "name")  # a sweep's name has no default
    assert "matches `^[A-Za-z0-9]" in _row(sweep, "name")


class _Documented(BaseModel):
    """A section."""

    size: int = Field(1, ge=1)
    """How big."""


class _Undocumented(BaseModel):
    """A section with one key that says nothing."""

    documented: int = 0
    """This one says something."""
    mode: Literal["a", "b"] = "a"
    inner: _Documented = Field(default_factory=_Documented)


def _kind(model: type[BaseModel]) -> Any:
    return config_reference.FileKind("Test file", model, "A test.")


def test_a_leaf_field_without_a_docstring_fails_the_generation():
    with pytest.raises(config_reference.UndocumentedFieldError, match=r"_Undocumented\.mode"):
        config_reference.render([_kind(_Undocumented)])


def test_a_section_field_is_documented_by_its_model():
    page = config_reference.render([_kind(_Documented)])
    assert "| `size` | `int` | `1` | ≥ 1 | How big. |" in page
