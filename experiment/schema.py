"""Walking a config's pydantic schema: which keys are sections, and readable error lines.

What ``experiment.config`` needs to merge based files section by section (``section_model``)
and to turn pydantic's errors into one line per problem that names the key path, the bad
value and what is allowed (``describe_error``, with a "did you mean" hint for a misspelt
key). The helpers take the section they walk (``root``) as an argument, so they serve the
whole ``ExperimentConfig`` and a part of it (``train.world``: a partial ``WorldConfig``).
"""

from __future__ import annotations

import math
import typing
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel

from dronesearch.envs.strict import unknown_key


@dataclass(frozen=True)
class MergeAs:
    """Field metadata: this mapping holds a partial ``model`` section.

    A config's ``base:`` and a sweep's overrides then merge it key by key, as they merge a
    section (``experiment.config.merge_over``), instead of replacing it whole as they replace
    a mapping that is data (``train.teammates``).
    """

    model: type[BaseModel]


def section_model(model: type[BaseModel], key: str) -> type[BaseModel] | None:
    """The section model of field ``key`` of ``model`` (None: not a field, or not a section).

    A section is a field typed as a pydantic model (or optionally one), or a mapping marked
    ``MergeAs``.
    """
    field = model.model_fields.get(key)
    if field is None:
        return None
    merge_as = next((m.model for m in field.metadata if isinstance(m, MergeAs)), None)
    if merge_as is not None:
        return merge_as
    args = typing.get_args(field.annotation) or (field.annotation,)
    return next((a for a in args if isinstance(a, type) and issubclass(a, BaseModel)), None)


def describe_error(
    err: Any, root: type[BaseModel], prefix: Sequence[str] = (), top_keys: Sequence[str] = ()
) -> str:
    """One line for a pydantic error of section ``root`` found at key path ``prefix``.

    ``top_keys``: keys allowed at ``root``'s level beside its fields (``base``), for the hint.
    """
    rel = [str(p) for p in err["loc"]]
    loc = [*prefix, *rel]
    path = ".".join(loc)
    if err["type"] == "extra_forbidden":
        allowed = allowed_keys(rel[:-1], root) + (list(top_keys) if len(rel) == 1 else [])
        return unknown_key(path, loc[-1], sorted(allowed))
    value = err.get("input")
    msg = err["msg"]
    if err["type"] == "value_error":
        msg = msg.removeprefix("Value error, ")
    if isinstance(value, dict) or not loc or err["type"] == "missing":  # no one bad value
        return f"{path or '(top level)'}: {msg}"
    return f"{path}: {value!r} is not allowed: {msg}"


def allowed_keys(loc: Sequence[str], root: type[BaseModel]) -> list[str]:
    """Field names of the section at ``loc`` under ``root``, for "did you mean" hints."""
    model = root
    for part in loc:
        if part.isdigit():  # an item of a list of sections (world.failures.scheduled.0)
            continue
        sub = section_model(model, part) or _list_item_model(model, part)
        if sub is None:
            return []
        model = sub
    return list(model.model_fields)


def _list_item_model(model: type[BaseModel], key: str) -> type[BaseModel] | None:
    """The section model of the items of field ``key`` if it is a list of sections."""
    field = model.model_fields.get(key)
    ann = field.annotation if field else None
    if typing.get_origin(ann) is not list:
        return None
    item = typing.get_args(ann)[0]
    return item if isinstance(item, type) and issubclass(item, BaseModel) else None


def booleans_as_numbers(data: Any, model: type[BaseModel], prefix: str = "") -> list[str]:
    """Key paths where YAML gave ``true``/``false`` for a number.

    Pydantic's lax mode would read ``n_drones: true`` as 1 drone.
    """
    if not isinstance(data, dict):
        return []
    out: list[str] = []
    for key, value in data.items():
        field = model.model_fields.get(str(key))
        if field is None:
            continue
        sub = section_model(model, str(key))
        args = typing.get_args(field.annotation) or (field.annotation,)
        if sub is not None:
            out += booleans_as_numbers(value, sub, f"{prefix}{key}.")
        elif isinstance(value, bool) and bool not in args and ({int, float} & set(args)):
            out.append(f"{prefix}{key}: {value!r} is not allowed: a number is expected")
    return out


def non_finite(data: Any, prefix: str = "") -> list[str]:
    """Key paths of NaN or infinite numbers (every size, rate and budget must be finite)."""
    if isinstance(data, dict):
        return [line for k, v in data.items() for line in non_finite(v, f"{prefix}{k}.")]
    if isinstance(data, list):
        return [line for i, v in enumerate(data) for line in non_finite(v, f"{prefix}{i}.")]
    if isinstance(data, float) and not math.isfinite(data):
        return [f"{prefix.rstrip('.')}: {data!r} is not allowed: the value must be finite"]
    return []
