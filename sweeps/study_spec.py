"""The study file of ``dronesearch tune``: a base config, a search space, trials and seeds.

```yaml
name: fast_a2c                 # the study folder's name (letters, digits, _ . -)
base: ../fast.yaml             # relative to this file (as a config's base is)
overrides: {train.total_steps: 3000000}   # fixed for every trial
space:                         # key path -> distribution
  learner.learning_rate: {type: float, low: 3.0e-4, high: 3.0e-3, log: true}
  learner.n_steps: {type: int, low: 8, high: 64, log: true}
  world.observation.features: {type: categorical, choices: [[paper, time], [paper]]}
trials: 20                     # complete or pruned trials in the study
seeds: [0]                     # each trial trains once per seed; the objective is the mean
objective: {episodes: 200, deterministic: true, seed: 777}
pruning: {evaluations: 3, episodes: 50, startup_trials: 3}
sampler: {type: tpe, seed: 0}
```

``load_study`` validates the file, then the base config with the overrides, then every
space key with each of its extreme values (the bounds, every choice) in turn, each through
``experiment.config.validate_config``: a misspelt key path or a value the config refuses
fails before anything runs, as a ``ConfigError`` naming the key path. A *combination* of
sampled values the config refuses is found per trial (``trial_config``): that trial fails
with the message, the study goes on.
"""

from __future__ import annotations

import copy
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, Field, ValidationError, field_validator, model_validator

from dronesearch.envs.strict import StrictModel, unknown_key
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
from dronesearch.sweeps.backends import cap_torch_threads
from dronesearch.sweeps.spec import _KEY, Seeds, _set_path


class FloatDist(StrictModel):
    """A real number in ``[low, high]``, log-uniform with ``log``, on a grid with ``step``."""

    type: Literal["float"]
    """Names this distribution."""
    low: float
    """Smallest value (inclusive)."""
    high: float
    """Largest value (inclusive)."""
    log: bool = False
    """Sample the logarithm uniformly (needs ``low`` > 0)."""
    step: float | None = Field(None, gt=0.0)
    """Sample only ``low``, ``low + step``, ... (``null``: any real number; not with ``log``)."""

    @model_validator(mode="after")
    def _bounds(self) -> FloatDist:
        if self.low > self.high:
            raise ValueError(f"low ({self.low}) must not exceed high ({self.high})")
        if self.log and self.low <= 0:
            raise ValueError(f"a log distribution needs low > 0, got {self.low}")
        if self.log and self.step is not None:
            raise ValueError("give either log or step, not both")
        return self


class IntDist(StrictModel):
    """An integer in ``[low, high]``, log-uniform with ``log``, every ``step`` otherwise."""

    type: Literal["int"]
    """Names this distribution."""
    low: int
    """Smallest value (inclusive)."""
    high: int
    """Largest value (inclusive)."""
    log: bool = False
    """Sample the logarithm uniformly (needs ``low`` >= 1; not with a ``step`` other than 1)."""
    step: int = Field(1, ge=1)
    """Sample only ``low``, ``low + step``, ..."""

    @model_validator(mode="after")
    def _bounds(self) -> IntDist:
        if self.low > self.high:
            raise ValueError(f"low ({self.low}) must not exceed high ({self.high})")
        if self.log and self.low < 1:
            raise ValueError(f"a log distribution needs low >= 1, got {self.low}")
        if self.log and self.step != 1:
            raise ValueError("give either log or step, not both")
        return self


class CategoricalDist(StrictModel):
    """One of ``choices``: numbers, strings, booleans, null, or lists and mappings of them."""

    type: Literal["categorical"]
    """Names this distribution."""
    choices: list[Any] = Field(min_length=1)
    """The values to choose among, each once."""

    @field_validator("choices")
    @classmethod
    def _distinct(cls, choices: list[Any]) -> list[Any]:
        dumped = [json.dumps(c, sort_keys=True) for c in choices]
        if len(set(dumped)) != len(dumped):
            raise ValueError(f"choices repeat: {choices}")
        return choices

    @property
    def encoded(self) -> bool:
        """Whether the choices go to Optuna as JSON strings (it takes only scalars)."""
        return any(isinstance(c, list | dict) for c in self.choices)

    def optuna_choices(self) -> list[Any]:
        """The choices as Optuna sees them (scalars, or every choice as a JSON string)."""
        if not self.encoded:
            return list(self.choices)
        return [json.dumps(c, sort_keys=True) for c in self.choices]

    def decode(self, value: Any) -> Any:
        """A value sampled by Optuna back as the choice written in the study file."""
        return json.loads(value) if self.encoded else value


_RESERVED = {
    "seed": "list the seeds in the study's `seeds:` instead",
    "name": "the study's `name:` names every trial",
}

Distribution = Annotated[FloatDist | IntDist | CategoricalDist, Field(discriminator="type")]
DIST_TYPES = ("float", "int", "categorical")


class Objective(StrictModel):
    """How a trained team is scored: greedy or sampled play on fresh paired episodes."""

    episodes: int = Field(200, ge=1)
    """Fresh paired episodes that score each trained team."""
    deterministic: bool = True
    """Learned policies act greedily (false: they sample their actions)."""
    seed: int = 777
    """Seed of the episodes; keep it apart from ``eval.seed`` so the final report is fresh."""
    n_worlds: int | None = Field(None, ge=1)
    """Episodes played at once (default: the config's ``eval.n_worlds``)."""


class Pruning(StrictModel):
    """Intermediate evaluations during training, judged by Optuna's ``MedianPruner``."""

    evaluations: int = Field(3, ge=0)
    """Evaluations per training run, evenly spaced inside it (0: no pruning)."""
    episodes: int = Field(50, ge=1)
    """Episodes of each intermediate evaluation."""
    seed: int | None = None
    """Seed of the intermediate episodes (default: the objective's seed)."""
    startup_trials: int = Field(3, ge=0)
    """Trials that finish before any is pruned."""
    warmup_evaluations: int = Field(0, ge=0)
    """Evaluations of each run before it may be pruned."""


class Sampler(StrictModel):
    """Optuna's sampler: ``tpe`` (the default, as RL Zoo) or ``random``."""

    type: Literal["tpe", "random"] = "tpe"
    """``tpe``: Optuna's ``TPESampler``; ``random``: its ``RandomSampler``."""
    seed: int | None = 0
    """Seed of the sampler; each worker and each resume draws its own points from it
    (``null``: unseeded)."""
    startup_trials: int = Field(5, ge=0)
    """``tpe``: random trials before the model of good and bad points takes over."""


class StudySpec(StrictModel):
    """The validated contents of a study file."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    """Name of the study folder under ``--out``."""
    description: str = ""
    """Free text, e.g. what the study looks for."""
    base: str | None = None
    """Base experiment config (YAML). ``None``: the defaults (the paper's Table I)."""
    overrides: dict[str, Any] = Field(default_factory=dict)
    """Key path -> value for every trial."""
    space: dict[str, Distribution] = Field(min_length=1)
    """Key path -> the distribution its value is sampled from."""
    trials: int = Field(20, ge=1)
    """Complete or pruned trials the study runs to (``--trials`` overrides it)."""
    seeds: Seeds = Field(default_factory=lambda: [0])
    """Each trial trains once per seed; its objective is the mean over the seeds."""
    objective: Objective = Field(default_factory=Objective)
    pruning: Pruning | None = Field(default_factory=Pruning)
    """``null``: no pruning."""
    sampler: Sampler = Field(default_factory=Sampler)

    @field_validator("space", "overrides", mode="before")
    @classmethod
    def _key_paths(cls, value: Any) -> Any:
        for key in value if isinstance(value, dict) else ():
            if not isinstance(key, str) or not _KEY.match(key):
                raise ValueError(f"{key!r} is not a key path like learner.learning_rate")
            head = key.split(".")[0]
            if head in _RESERVED:
                raise ValueError(f"{key!r} cannot be tuned: {_RESERVED[head]}")
        return value

    @model_validator(mode="after")
    def _apart(self) -> StudySpec:
        both = sorted(set(self.space) & set(self.overrides))
        if both:
            raise ValueError(f"key paths both in space and overrides: {', '.join(both)}")
        return self

    @property
    def prunes(self) -> bool:
        """Whether trials are evaluated during training and may be pruned."""
        return self.pruning is not None and self.pruning.evaluations > 0


@dataclass(frozen=True)
class Study:
    """A loaded study file: its spec and the base config data with the overrides applied."""

    spec: StudySpec
    path: Path
    text: str
    base_data: dict[str, Any]


def load_study(path: str | Path) -> Study:
    """Read and validate a study file (see the module docstring); raises ``ConfigError``."""
    path = Path(path)
    raw = read_yaml(path)
    try:
        spec = StudySpec.model_validate(raw)
    except ValidationError as exc:
        lines = [_explain(err) for err in exc.errors()]
        raise ConfigError(f"{path}: invalid study file\n  " + "\n  ".join(lines)) from None
    data = read_config_data(resolve_base(spec.base, path)) if spec.base is not None else {}
    for key, value in spec.overrides.items():
        _set_path(data, key, value, f"{path}: overrides")
    resolve_files(data, path.parent)  # a file the study file names: relative to it
    study = Study(spec=spec, path=path, text=path.read_text(), base_data=data)
    base = trial_config(study, {}, spec.seeds[0], f"{path}: base with overrides")
    if spec.prunes and base.train.total_steps is None:
        raise ConfigError(
            f"{path}: pruning: needs a step budget (train.total_steps) to space its "
            "evaluations; set it in overrides, or set pruning: null"
        )
    for key, dist in spec.space.items():
        for value in extremes(dist):
            where = f"{path}: space.{key}: value {value!r}"
            trial_config(study, {key: value}, spec.seeds[0], where)
    return study


def extremes(dist: FloatDist | IntDist | CategoricalDist) -> list[Any]:
    """The values of a distribution checked at load: its bounds, or all its choices."""
    if isinstance(dist, CategoricalDist):
        return list(dist.choices)
    return [dist.low, dist.high] if dist.low != dist.high else [dist.low]


def trial_config(
    study: Study,
    params: dict[str, Any],
    seed: int,
    source: str = "trial",
    threads: int | None = None,
) -> ExperimentConfig:
    """The full experiment config of one point of the space and one seed, validated.

    ``threads``: the trial's CPU reservation, the cap on its ``train.torch_threads``
    (``backends.cap_torch_threads``).
    """
    data = copy.deepcopy(study.base_data)
    for key, value in params.items():
        _set_path(data, key, value, source)
    resolve_files(data, study.path.parent)
    data["seed"] = seed
    data["name"] = study.spec.name
    cfg = validate_config(data, source=source, set_keys=[*study.spec.overrides, *params])
    if threads is None:
        return cfg
    return validate_config(cap_torch_threads(cfg.to_dict(), threads), source=source)


def _explain(err: Any) -> str:
    """One error line, with the space's key path kept whole and the union tag dropped."""
    loc = [str(part) for part in err["loc"]]
    tag = None
    if loc[:1] == ["space"] and len(loc) >= 3 and loc[2] in DIST_TYPES:
        tag = loc.pop(2)  # pydantic names the member of the distribution union it tried
    path = ".".join(loc)
    if err["type"] in ("union_tag_invalid", "union_tag_not_found"):
        return f"{path}.type: give one of {', '.join(DIST_TYPES)} (got {_tag_of(err)!r})"
    if err["type"] == "extra_forbidden":
        model = _SECTIONS.get(tag or (loc[0] if len(loc) == 2 else ""), StudySpec)
        return unknown_key(path, loc[-1], list(model.model_fields))
    return describe_error({**err, "loc": tuple(loc)}, StudySpec)


def _tag_of(err: Any) -> Any:
    """The ``type`` given to a space entry (None when missing)."""
    value = err.get("input")
    return value.get("type") if isinstance(value, dict) else None


_SECTIONS: dict[str, type[BaseModel]] = {
    "float": FloatDist,
    "int": IntDist,
    "categorical": CategoricalDist,
    "objective": Objective,
    "pruning": Pruning,
    "sampler": Sampler,
}
