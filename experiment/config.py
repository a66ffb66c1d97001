"""The experiment config: one YAML file with a section per layer, typed and strict.

```yaml
base: ../fast.yaml  # optional: another experiment config this one changes (relative to this file)
name: paper
seed: 0
world:    {...}   # envs.config.WorldConfig
learner:  {...}   # agents.config.LearnerConfig (SB3 argument names)
baselines: {...}  # agents.config.BaselinesConfig
train:    {...}   # experiment.sections.TrainConfig
eval:     {...}   # experiment.sections.EvalConfig
```

A config with ``base:`` holds only what it changes: its sections are merged key by key over
the base file's (itself perhaps based on another), and a list, a value or a mapping that is
data (``train.teammates``) replaces the base's whole. ``load_config`` reads the file,
follows its ``base`` chain, applies ``--set key.path=value`` overrides and validates the
whole. Any problem raises ``ConfigError`` naming the key path, the bad value and what is
allowed (and the nearest valid key for a misspelt one).
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, Field, ValidationError, model_validator

from dronesearch.agents.config import BaselinesConfig, LearnerConfig
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.observation import observation_layout
from dronesearch.envs.strict import StrictModel
from dronesearch.experiment.errors import ConfigError
from dronesearch.experiment.schema import (
    booleans_as_numbers,
    describe_error,
    non_finite,
    section_model,
)
from dronesearch.experiment.sections import EvalConfig, TrainConfig


class ExperimentConfig(StrictModel):
    """Everything a run needs; saved resolved into every run folder."""

    name: str = Field("experiment", pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")
    """Short name of the experiment, used in run folder names: a safe file name (letters,
    digits, ``_ . -``, at most 64, not starting with a dot), so a run can never be written
    outside ``--out``."""
    seed: int = Field(0, ge=0, le=2**32 - 1)
    """Run seed; each drone's model and the worlds derive their seeds from it."""
    world: WorldConfig = Field(default_factory=WorldConfig)
    learner: LearnerConfig = Field(default_factory=LearnerConfig)
    baselines: BaselinesConfig = Field(default_factory=BaselinesConfig)
    train: TrainConfig = Field(default_factory=TrainConfig)
    eval: EvalConfig = Field(default_factory=EvalConfig)

    @model_validator(mode="after")
    def _budget_for_the_team(self) -> ExperimentConfig:
        # First of the validators: those below read the resolved budget. The map is then
        # cleared, so that the resolved config (a run folder's, a sweep trial's) holds its
        # budget in total_steps alone: a team the map does not name resolves as without it.
        table = self.train.total_steps_by_team_size
        if table:
            if self.world.n_drones in table:
                self.train.total_steps = table[self.world.n_drones]
            self.train.total_steps_by_team_size = {}
        return self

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

    @model_validator(mode="after")
    def _warmup_needs_a_step_budget(self) -> ExperimentConfig:
        if self.learner.learning_rate_warmup_fraction > 0 and self.train.total_steps is None:
            raise ValueError(
                f"learner.learning_rate_warmup_fraction = "
                f"{self.learner.learning_rate_warmup_fraction} ramps the rate in over a share "
                "of train.total_steps, which is unset (the rate would stay 0): set "
                "train.total_steps, or the warm-up to 0"
            )
        return self

    @property
    def training_world(self) -> WorldConfig:
        """The world the run trains in: ``world`` with ``train.world`` merged over it.

        Merged as a based file's sections are; ``validate_config`` has checked it.
        """
        if not self.train.world:
            return self.world
        return WorldConfig.model_validate(_training_world_data(self))

    @model_validator(mode="after")
    def _fits_in_memory(self) -> ExperimentConfig:
        need, limit = memory_estimate_bytes(self), memory_limit_bytes()
        if need > limit:
            raise ValueError(
                f"this config needs about {need / 2**30:.1f} GiB (rollout buffers of "
                f"train.n_worlds x learner.n_steps x the observation per learning drone, and "
                f"coverage grids of train.n_worlds and eval.n_worlds worlds), more than the "
                f"{limit / 2**30:.1f} GiB allowed on this machine; lower train.n_worlds, "
                "learner.n_steps, eval.n_worlds or world.n_drones, or coarsen "
                "world.observation.coverage_cell_m"
            )
        return self

    @property
    def learner_drones(self) -> list[int]:
        """Indices of the drones that learn (all but ``train.teammates``)."""
        return [d for d in range(self.world.n_drones) if d not in self.train.teammates]

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form, as written to ``config.yaml`` in a run folder."""
        return self.model_dump(mode="json")


def memory_estimate_bytes(cfg: ExperimentConfig) -> int:
    """A generous estimate of the memory a run of ``cfg`` allocates, in bytes.

    Each learning drone's rollout buffer holds ``n_worlds x n_steps`` observations (float32)
    plus a few float32 scalars per slot, twice over for SB3's tensors; every world keeps a
    boolean coverage grid per drone; the evaluation plays ``eval.n_worlds`` worlds at once.
    """
    world = cfg.world
    rows, cols = world.grid_shape
    cells = rows * cols
    obs_dim = len(observation_layout(world))
    learners = 1 if cfg.learner.sharing == "shared" else len(cfg.learner_drones)
    slots = cfg.train.n_worlds * cfg.learner.n_steps * (world.n_drones if learners == 1 else 1)
    buffers = 2 * learners * slots * (obs_dim + 8) * 4
    worlds = (cfg.train.n_worlds + cfg.eval.n_worlds) * world.n_drones * (cells + obs_dim * 8)
    return int(buffers + worlds + 512 * 2**20)  # + the interpreter, torch and the models


def memory_limit_bytes() -> int:
    """Three quarters of this machine's physical memory (or 16 GiB if it cannot be read)."""
    try:
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        total = 16 * 2**30 * 4 // 3
    return int(total * 3 // 4)


def load_config(
    path: str | Path | None = None, overrides: list[str] | None = None
) -> ExperimentConfig:
    """Read a YAML experiment config, apply ``key.path=value`` overrides and validate it."""
    data: dict[str, Any] = {}
    chain: list[Path] = []  # the files read: this one, then its bases
    if path is not None:
        data = _read_with_bases(Path(path), chain)
    for item in overrides or []:
        apply_override(data, item)
    source = str(path) if path is not None else "config"
    if len(chain) > 1:  # name the base files too: a bad key may be in one of them
        source += f" (over {', then '.join(str(p) for p in chain[1:])})"
    keys = [item.split("=", 1)[0].strip() for item in overrides or []]
    return validate_config(data, source=source, set_keys=keys)


def read_yaml(path: str | Path) -> dict[str, Any]:
    """Load a YAML mapping, turning I/O and syntax problems into ``ConfigError``."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"config file not found: {p}")
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{p}: cannot read the config: {exc}") from None
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)
    except yaml.YAMLError as exc:
        raise ConfigError(f"{p}: not valid YAML: {exc}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(
            f"{p}: the top level must be a mapping of sections, got {type(data).__name__}"
        )
    return data


BASE_KEY = "base"
"""The top-level key naming the config file another one is written against."""


def read_config_data(path: str | Path) -> dict[str, Any]:
    """An experiment config file as plain data, with its ``base`` chain merged in.

    ``base`` is a path relative to the file's own folder (or absolute); ``null`` means none.
    The file's sections are merged key by key over the base's; any other value (a list, or
    a mapping that is data, such as ``train.teammates``) replaces the base's. A chain that
    returns to a file it has passed is refused, as is a missing base.
    """
    return _read_with_bases(Path(path), [])


def _read_with_bases(path: Path, chain: list[Path]) -> dict[str, Any]:
    """``path``'s data over its base's; ``chain`` collects the files read, this one first."""
    data = read_yaml(path)
    chain.append(path)
    resolve_files(data, path.parent)
    base = data.pop(BASE_KEY, None)
    if base is None:
        return data
    if not isinstance(base, str) or not base.strip():
        raise ConfigError(
            f"{path}: base: {base!r} is not allowed: the path of another experiment config "
            "file (relative to this file), or null for none, is expected"
        )
    base_path = resolve_base(base, path)
    if base_path.resolve() in [p.resolve() for p in chain]:
        loop = " -> ".join(str(p) for p in (*chain, base_path))
        raise ConfigError(f"{path}: base: {base!r} makes a loop of base files: {loop}")
    try:
        under = _read_with_bases(base_path, chain)
    except ConfigError as exc:
        if str(exc).startswith(f"{base_path}: base: "):  # already says where it came from
            raise
        raise ConfigError(f"{path}: base: {base!r}: {exc}") from None
    return merge_over(under, data)


FILE_KEYS = (("world", "targets_prior", "file"), ("train", "world", "targets_prior", "file"))
"""Key paths of the config values that name a file (``world.targets_prior.file``)."""


def resolve_files(data: dict[str, Any], folder: Path) -> None:
    """Make the relative file paths of ``data`` (``FILE_KEYS``) absolute from ``folder``, in place.

    A config file names a file relative to its own folder, as ``base:`` does, so it means the
    same from any working directory; the absolute path is what the resolved config keeps.
    """
    for keys in FILE_KEYS:
        node: Any = data
        for key in keys[:-1]:
            node = node.get(key) if isinstance(node, dict) else None
        value = node.get(keys[-1]) if isinstance(node, dict) else None
        if isinstance(value, str) and value.strip() and not Path(value).expanduser().is_absolute():
            node[keys[-1]] = str((folder / value).resolve())


def resolve_base(base: str, named_in: Path) -> Path:
    """The file a ``base:`` names: relative to the folder of the file ``named_in`` (or absolute).

    One rule for experiment configs, sweep files and study files alike, so a file means the same
    from any working directory. A base that is missing there but found relative to the working
    directory is still refused, with the path to write instead.
    """
    base_path = Path(base) if Path(base).is_absolute() else named_in.parent / base
    if base_path.is_dir():
        raise ConfigError(
            f"{named_in}: base: {base!r} is a folder, not a config file ({base_path})"
        )
    if not base_path.is_file():
        hint = ""
        if Path(base).is_file():
            relative = os.path.relpath(Path(base).resolve(), named_in.parent.resolve())
            hint = (
                f"; {base!r} exists relative to the working directory, but a base is relative "
                f"to the file that names it: write base: {Path(relative).as_posix()}"
            )
        raise ConfigError(f"{named_in}: base: {base!r} not found (looked for {base_path}){hint}")
    return base_path


def merge_over(
    base: dict[str, Any], changes: dict[str, Any], model: type[BaseModel] | None = None
) -> dict[str, Any]:
    """``base`` with ``changes`` merged in: config sections key by key, anything else replaced.

    ``model`` is the section both describe (the whole ``ExperimentConfig`` by default): a key
    is merged only where that section's field is itself a section, so a mapping that is data
    (``train.teammates``: drone -> policy) is replaced whole, as ``--set`` replaces it.
    """
    model = ExperimentConfig if model is None else model
    out = dict(base)
    for key, value in changes.items():
        sub = section_model(model, str(key))
        if sub is not None and isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge_over(out[key], value, sub)
        else:
            out[key] = value
    return out


class _UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing a key given twice in one mapping.

    PyYAML keeps the last one silently, so a duplicated section would drop half a config.
    """

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        """Build the mapping, after checking its keys are distinct."""
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r}", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def apply_override(data: dict[str, Any], item: str) -> None:
    """Apply one ``key.path=value`` override in place; the value is parsed as YAML."""
    if "=" not in item:
        raise ConfigError(f"override {item!r} must look like key.path=value")
    key, raw = item.split("=", 1)
    parts = key.strip().split(".")
    if parts == [BASE_KEY]:
        raise ConfigError(
            f"override {item!r}: `base` is read from a config file only; write a file with "
            "`base: ...` and the changes instead"
        )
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


def validate_config(
    data: dict[str, Any], source: str = "config", set_keys: Sequence[str] = ()
) -> ExperimentConfig:
    """Build an ``ExperimentConfig`` from plain data, with readable errors.

    ``set_keys``: the key paths set over the config's files (``--set``, a sweep's grid and
    overrides, a study's parameters), checked for values the config would ignore.
    """
    try:
        cfg = ExperimentConfig.model_validate(data)
    except ValidationError as exc:
        lines = [describe_error(e, ExperimentConfig, top_keys=[BASE_KEY]) for e in exc.errors()]
        raise ConfigError(f"{source}: invalid config\n  " + "\n  ".join(lines)) from None
    lines = booleans_as_numbers(data, ExperimentConfig) + non_finite(cfg.to_dict())
    lines += _training_world_problems(cfg) + _ignored_budget(data, cfg, set_keys)
    if lines:
        raise ConfigError(f"{source}: invalid config\n  " + "\n  ".join(lines))
    return cfg


def _ignored_budget(
    data: dict[str, Any], cfg: ExperimentConfig, set_keys: Sequence[str]
) -> list[str]:
    """A ``train.total_steps`` set on purpose that the team's budget would replace, if any.

    ``train.total_steps_by_team_size`` replaces it for the team sizes it names, so it would be
    ignored without a word. The validator has cleared the map: it is read from ``data``.
    """
    if "train.total_steps" not in set_keys:
        return []
    train = data.get("train") or {}
    table = {int(k): v for k, v in (train.get("total_steps_by_team_size") or {}).items()}
    n = cfg.world.n_drones
    if n not in table:
        return []
    return [
        f"train.total_steps = {train.get('total_steps')} would be ignored: "
        f"train.total_steps_by_team_size gives {n} drones {table[n]}; change it there, "
        "or clear it (train.total_steps_by_team_size={})"
    ]


def _training_world_data(cfg: ExperimentConfig) -> dict[str, Any]:
    """``world``'s data with ``train.world`` merged over it (sections key by key)."""
    return merge_over(cfg.world.model_dump(), cfg.train.world, WorldConfig)


def _training_world_problems(cfg: ExperimentConfig) -> list[str]:
    """Why ``train.world`` cannot be the world the run trains in, one line per problem."""
    if not cfg.train.world:
        return []
    data = _training_world_data(cfg)
    try:
        trained = WorldConfig.model_validate(data)
    except ValidationError as exc:
        return [describe_error(e, WorldConfig, ("train", "world")) for e in exc.errors()]
    if trained.n_drones != cfg.world.n_drones or (
        observation_layout(trained) != observation_layout(cfg.world)
    ):
        return [
            "train.world must keep world's team (n_drones) and observation layout "
            "(observation.features and the grid they cover): the trained models play world"
        ]
    return []


def as_resolved(data: dict[str, Any]) -> dict[str, Any]:
    """A stored config's plain data through today's types (every default filled in).

    So that the same config written another way (a key given at its default, a key added
    since) compares equal; data today's types refuse comes back as it was.
    """
    try:
        return ExperimentConfig.model_validate(data).to_dict()
    except ValueError:
        return data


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
