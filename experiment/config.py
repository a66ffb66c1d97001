"""The experiment config: one YAML file with a section per layer, typed and strict.

```yaml
name: paper
seed: 0
world:    {...}   # envs.config.WorldConfig
learner:  {...}   # agents.config.LearnerConfig (SB3 argument names)
baselines: {...}  # agents.config.BaselinesConfig
train:    {...}   # train.config.TrainConfig
eval:     {...}   # eval.config.EvalConfig
```

``load_config`` reads the file, applies ``--set key.path=value`` overrides and validates the
whole. Any problem raises ``ConfigError`` naming the key path, the bad value and what is
allowed (and the nearest valid key for a misspelt one).
"""

from __future__ import annotations

import argparse
import difflib
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from dronesearch.agents.config import BaselinesConfig, LearnerConfig
from dronesearch.envs.config import WorldConfig
from dronesearch.experiment.errors import ConfigError
from dronesearch.experiment.sections import EvalConfig, TrainConfig


class ExperimentConfig(BaseModel):
    """Everything a run needs; saved resolved into every run folder."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True)

    name: str = "experiment"
    """Short name of the experiment, used in run folder names."""
    seed: int = 0
    """Run seed; each drone's model and the worlds derive their seeds from it."""
    world: WorldConfig = Field(default_factory=WorldConfig)
    learner: LearnerConfig = Field(default_factory=LearnerConfig)
    baselines: BaselinesConfig = Field(default_factory=BaselinesConfig)
    train: TrainConfig = Field(default_factory=TrainConfig)
    eval: EvalConfig = Field(default_factory=EvalConfig)

    @model_validator(mode="after")
    def _teammates_fit_the_team(self) -> ExperimentConfig:
        n = self.world.n_drones
        bad = sorted(d for d in self.train.teammates if not 0 <= d < n)
        if bad:
            raise ValueError(
                f"train.teammates names drones {bad}, but world.n_drones={n} (drones 0..{n - 1})"
            )
        if len(self.train.teammates) >= n:
            raise ValueError("train.teammates drives every drone: leave at least one learner")
        return self

    @property
    def learner_drones(self) -> list[int]:
        """Indices of the drones that learn (all but ``train.teammates``)."""
        return [d for d in range(self.world.n_drones) if d not in self.train.teammates]

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form, as written to ``config.yaml`` in a run folder."""
        return self.model_dump(mode="json")


def load_config(
    path: str | Path | None = None, overrides: list[str] | None = None
) -> ExperimentConfig:
    """Read a YAML experiment config, apply ``key.path=value`` overrides and validate it."""
    data: dict[str, Any] = {}
    if path is not None:
        data = read_yaml(path)
    for item in overrides or []:
        apply_override(data, item)
    return validate_config(data, source=str(path) if path else "config")


def read_yaml(path: str | Path) -> dict[str, Any]:
    """Load a YAML mapping, turning I/O and syntax problems into ``ConfigError``."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"config file not found: {p}")
    try:
        data = yaml.safe_load(p.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"{p}: not valid YAML: {exc}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(
            f"{p}: the top level must be a mapping of sections, got {type(data).__name__}"
        )
    return data


def apply_override(data: dict[str, Any], item: str) -> None:
    """Apply one ``key.path=value`` override in place; the value is parsed as YAML."""
    if "=" not in item:
        raise ConfigError(f"override {item!r} must look like key.path=value")
    key, raw = item.split("=", 1)
    parts = key.strip().split(".")
    if not all(parts):
        raise ConfigError(f"override {item!r}: empty key in path {key!r}")
    node = data
    for part in parts[:-1]:
        child = node.setdefault(part, {})
        if not isinstance(child, dict):
            raise ConfigError(f"override {item!r}: {part!r} is a value, not a section")
        node = child
    try:
        node[parts[-1]] = yaml.safe_load(raw)
    except yaml.YAMLError:
        node[parts[-1]] = raw


def validate_config(data: dict[str, Any], source: str = "config") -> ExperimentConfig:
    """Build an ``ExperimentConfig`` from plain data, with readable errors."""
    try:
        return ExperimentConfig.model_validate(data)
    except ValidationError as exc:
        lines = [_describe(err, data) for err in exc.errors()]
        raise ConfigError(f"{source}: invalid config\n  " + "\n  ".join(lines)) from None


def _describe(err: Any, data: dict[str, Any]) -> str:
    loc = [str(p) for p in err["loc"]]
    path = ".".join(loc)
    if err["type"] == "extra_forbidden":
        allowed = _allowed_keys(loc[:-1])
        close = difflib.get_close_matches(loc[-1], allowed, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        return f"{path}: unknown key{hint} (allowed: {', '.join(sorted(allowed))})"
    value = err.get("input")
    msg = err["msg"]
    if err["type"] == "value_error":
        msg = msg.removeprefix("Value error, ")
    if isinstance(value, dict) or not loc:  # a rule across several keys of a section
        return f"{path or '(top level)'}: {msg}"
    return f"{path}: {value!r} is not allowed: {msg}"


def _allowed_keys(loc: list[str]) -> list[str]:
    """Field names of the config section at ``loc`` (for "did you mean" hints)."""
    model: type[BaseModel] = ExperimentConfig
    for part in loc:
        field = model.model_fields.get(part)
        ann = getattr(field, "annotation", None) if field else None
        if not (isinstance(ann, type) and issubclass(ann, BaseModel)):
            return []
        model = ann
    return list(model.model_fields)


def diff_key_paths(a: Any, b: Any, prefix: str = "") -> list[str]:
    """Key paths where two nested plain-data configs differ (for "config changed" errors)."""
    if isinstance(a, dict) and isinstance(b, dict):
        out: list[str] = []
        for key in sorted(set(a) | set(b)):
            out += diff_key_paths(a.get(key), b.get(key), f"{prefix}{key}.")
        return out
    return [] if a == b else [prefix.rstrip(".")]


def add_set_argument(parser: argparse.ArgumentParser, note: str = "") -> None:
    """The ``--set key.path=value`` option every config-reading command shares."""
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY.PATH=VALUE",
        help=f"override a config value, e.g. --set world.n_drones=5 (repeatable){note}",
    )
