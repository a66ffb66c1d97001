"""The one base of every config and spec model: strict, validated on assignment, documented.

Every section of an experiment config (``envs.config``, ``agents.config``,
``experiment.sections``, ``experiment.config``) and of a sweep or study file
(``sweeps.spec``, ``sweeps.study_spec``) derives from ``StrictModel``, so they all refuse
an unknown key, validate a value set after construction, and take each field's attribute
docstring as its pydantic description (``model_fields[name].description``, what a config
reference is generated from). ``unknown_key`` is the error line for a refused key, with
the nearest allowed key as a hint. It lives in the lowest layer so every layer may use it.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence

from pydantic import BaseModel, ConfigDict

STRICT = ConfigDict(extra="forbid", validate_assignment=True, use_attribute_docstrings=True)
"""Unknown keys are errors, assignments are validated, field docstrings are descriptions."""


class StrictModel(BaseModel):
    """Base of every config section and spec file model (see the module docstring)."""

    model_config = STRICT


def unknown_key(path: str, key: str, allowed: Sequence[str]) -> str:
    """The error line for ``key`` (at key path ``path``), which is not among ``allowed``.

    E.g. ``world.n_drone: unknown key; did you mean 'n_drones'? (allowed: ...)``; the
    allowed keys are listed in the order given.
    """
    close = difflib.get_close_matches(key, list(allowed), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return f"{path}: unknown key{hint} (allowed: {', '.join(allowed)})"
