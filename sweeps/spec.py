"""The sweep file: a base experiment config, a grid of key-path values and a list of seeds.

```yaml
name: fig7_team_size          # the sweep folder's name (letters, digits, _ . -)
base: ../fast.yaml            # relative to this file (as a config's base is)
grid:                         # cartesian product over these key paths
  world.n_drones: [2, 3, 4, 5, 6]
overrides:                    # fixed values for every trial, applied before the grid
  train.time_budget_s: 300
seeds: [0, 1, 2, 3, 4]        # every grid point runs once per seed
eval:                         # the evaluation after training (defaults: the config's eval)
  episodes: 500
  policies: [learned, random, wall_avoiding, lawnmower]
```

``grid`` may also hold ``base: [a.yaml, b.yaml]`` to compare whole configs (then the top-level
``base`` must be absent). ``load_sweep`` validates the file and then *every trial's config*
with ``dronesearch.experiment.config.validate_config``, so a misspelt key path or a bad value fails
before anything runs, as a ``ConfigError`` naming the key path.
"""

from __future__ import annotations

import copy
import itertools
import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

from pydantic import (
    AfterValidator,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from dronesearch.envs.strict import StrictModel
from dronesearch.experiment.config import (
    ExperimentConfig,
    read_config_data,
    read_yaml,
    resolve_base,
    resolve_files,
    validate_config,
)
from dronesearch.experiment.errors import ConfigError
from dronesearch.experiment.schema import describe_error
from dronesearch.experiment.sections import PolicyField

_KEY = re.compile(r"^[A-Za-z_]\w*(\.[A-Za-z_]\w*)*$")
_RESERVED = {
    "seed": "list the seeds in the sweep's `seeds:` instead",
    "name": "the sweep's `name:` names every trial",
}


def _unique_seeds(seeds: list[int]) -> list[int]:
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"seeds repeat: {seeds}")
    return seeds


Seeds = Annotated[
    list[Annotated[int, Field(ge=0, le=2**32 - 1)]],
    Field(min_length=1),
    AfterValidator(_unique_seeds),
]
"""The seeds of a sweep or a study: at least one, each once."""
BASE_KEY = "base"
"""The grid key that switches the whole base config file."""


class SweepEval(StrictModel):
    """How each trial evaluates its trained team; ``None`` keeps the trial config's value."""

    enabled: bool = True
    """Evaluate after training (off: train only)."""
    episodes: int | None = Field(None, ge=1)
    """Paired episodes per policy (the paper: 500)."""
    policies: list[PolicyField] | None = Field(None, min_length=1)
    """Policies to play: ``learned`` and the baselines (``random``, ``wall_avoiding``,
    ``wall_avoiding_safe``, ``lawnmower``)."""
    seed: int | None = None
    """Seed of the evaluation episodes (the same for every trial, so trials are paired)."""
    deterministic: bool | None = None
    """Learned policies act greedily."""


class SweepSpec(StrictModel):
    """The validated contents of a sweep file."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    """Name of the sweep folder under ``--out``."""
    description: str = ""
    """Free text, e.g. which figure of the paper this reproduces."""
    base: str | None = None
    """Base experiment config (YAML). ``None``: the defaults (the paper's Table I)."""
    grid: dict[str, list[Any]] = Field(default_factory=dict)
    """Key path -> values; the trials are the cartesian product (in file order)."""
    overrides: dict[str, Any] = Field(default_factory=dict)
    """Key path -> value for every trial."""
    seeds: Seeds = Field(default_factory=lambda: [0])
    """Seeds; each grid point runs once per seed."""
    eval: SweepEval = Field(default_factory=SweepEval)

    @field_validator("grid", "overrides")
    @classmethod
    def _key_paths(cls, value: dict[str, Any]) -> dict[str, Any]:
        for key in value:
            if key == BASE_KEY:
                continue
            if not _KEY.match(key):
                raise ValueError(f"{key!r} is not a key path like world.n_drones")
            head = key.split(".")[0]
            if head in _RESERVED:
                raise ValueError(f"{key!r} cannot be swept: {_RESERVED[head]}")
        return value

    @field_validator("grid")
    @classmethod
    def _grid_values(cls, grid: dict[str, list[Any]]) -> dict[str, list[Any]]:
        for key, values in grid.items():
            if not values:
                raise ValueError(f"{key}: give at least one value")
            dumped = [json.dumps(v, sort_keys=True) for v in values]
            if len(set(dumped)) != len(dumped):
                raise ValueError(f"{key}: values repeat: {values}")
            if key == BASE_KEY and not all(isinstance(v, str) for v in values):
                raise ValueError(f"{key}: values must be config file paths, got {values}")
        return grid

    @model_validator(mode="after")
    def _consistent(self) -> SweepSpec:
        both = sorted(set(self.grid) & set(self.overrides))
        if both:
            raise ValueError(f"key paths both in grid and overrides: {', '.join(both)}")
        if BASE_KEY in self.overrides:
            raise ValueError("overrides cannot hold `base`; set the top-level base")
        if BASE_KEY in self.grid and self.base is not None:
            raise ValueError("set either the top-level `base` or a `base` list in grid, not both")
        return self


@dataclass(frozen=True)
class Trial:
    """One grid point and one seed, with its fully validated experiment config."""

    trial_id: str
    """Readable and unique, e.g. ``n_drones=3__seed=0``; the trial folder's name."""
    params: dict[str, Any]
    """Grid key path -> this trial's value (``base`` as written in the sweep file)."""
    seed: int
    config: ExperimentConfig


@dataclass(frozen=True)
class Sweep:
    """A loaded sweep file and its expanded trials."""

    spec: SweepSpec
    path: Path
    text: str
    """The sweep file as written (copied into the sweep folder)."""
    trials: list[Trial]


def load_sweep(path: str | Path) -> Sweep:
    """Read, validate and expand a sweep file; raises ``ConfigError`` naming the key path."""
    path = Path(path)
    raw = read_yaml(path)
    try:
        spec = SweepSpec.model_validate(raw)
    except ValidationError as exc:
        lines = [describe_error(err, SweepSpec) for err in exc.errors()]
        raise ConfigError(f"{path}: invalid sweep file\n  " + "\n  ".join(lines)) from None
    return Sweep(spec=spec, path=path, text=path.read_text(), trials=expand(spec, path))


def expand(spec: SweepSpec, path: Path) -> list[Trial]:
    """All trials of ``spec`` (grid product x seeds, seeds innermost), each config validated."""
    bases: dict[str, dict[str, Any]] = {}
    for base in spec.grid.get(BASE_KEY, [spec.base]):
        bases[str(base)] = read_config_data(resolve_base(base, path)) if base is not None else {}
    keys = list(spec.grid)
    labels = _labels(keys)
    trials: list[Trial] = []
    seen: dict[str, dict[str, Any]] = {}
    for values in itertools.product(*(spec.grid[k] for k in keys)):
        params = dict(zip(keys, values, strict=True))
        for seed in spec.seeds:
            parts = [f"{labels[k]}={_format(k, v)}" for k, v in params.items()]
            trial_id = "__".join([*parts, f"seed={seed}"])
            if trial_id in seen:
                raise ConfigError(
                    f"{path}: grid values {seen[trial_id]} and {params} give the same trial id "
                    f"{trial_id!r}; make the values distinct"
                )
            seen[trial_id] = params
            data = copy.deepcopy(bases[str(params.get(BASE_KEY, spec.base))])
            for key, value in spec.overrides.items():
                _set_path(data, key, value, f"{path}: overrides")
            for key, value in params.items():
                if key != BASE_KEY:
                    _set_path(data, key, value, f"{path}: grid")
            resolve_files(data, path.parent)  # a file the sweep file names: relative to it
            data["seed"] = seed
            data["name"] = spec.name
            config = validate_config(
                data, source=f"{path}: trial {trial_id}", set_keys=[*spec.overrides, *params]
            )
            trials.append(Trial(trial_id=trial_id, params=params, seed=seed, config=config))
    return trials


def _set_path(data: dict[str, Any], key: str, value: Any, where: str) -> None:
    parts = key.split(".")
    node = data
    for i, part in enumerate(parts[:-1]):
        child = node.setdefault(part, {})
        if not isinstance(child, dict):
            prefix = ".".join(parts[: i + 1])
            raise ConfigError(f"{where}: {key}: {prefix!r} is a value, not a section")
        node = child
    node[parts[-1]] = copy.deepcopy(value)


def _labels(keys: list[str]) -> dict[str, str]:
    """Short names for trial ids: the last part of each key path, or all of it if ambiguous."""
    leaves = [k.rsplit(".", 1)[-1] for k in keys]
    return {
        k: (leaf if leaves.count(leaf) == 1 else k) for k, leaf in zip(keys, leaves, strict=True)
    }


def _format(key: str, value: Any) -> str:
    """A grid value as a file-name-safe string: lists joined by '+', floats short."""
    if key == BASE_KEY:
        text = Path(str(value)).stem
    elif isinstance(value, bool) or value is None:
        text = json.dumps(value)
    elif isinstance(value, float):
        text = f"{value:g}"
    elif isinstance(value, list | tuple):
        text = "+".join(_format("", v) for v in value)
    elif isinstance(value, dict):
        text = json.dumps(value, sort_keys=True, separators=(",", ":"))
    else:
        text = str(value)
    return re.sub(r"[^A-Za-z0-9_.+,:-]", "-", text) or "-"
