"""Griffe extension of the API reference: env docstrings as Python shows them, tables filled.

The Gymnasium and PettingZoo env classes write their action and observation tables once, in
``envs.faces.SHARED_DOCS``, and ``@fill_shared_docs`` puts them into the class docstring at
import time. Griffe reads docstrings from the source, where the ``{action_table}``
placeholders are still empty; for a class so decorated this extension takes the docstring
of the imported class instead (what ``help()`` shows), so the pages show the real tables.
Every other docstring is still read statically (attribute docstrings need the source).

mkdocs.yml loads it: ``extensions: [scripts/griffe_shared_docs.py:SharedDocs]``.
"""

from __future__ import annotations

import inspect
from typing import Any

import griffe

DECORATOR = "fill_shared_docs"


class SharedDocs(griffe.Extension):
    """Replace the static docstring of each ``@fill_shared_docs`` class by its runtime one."""

    def on_class_instance(self, *, cls: griffe.Class, **kwargs: Any) -> None:
        """Called by griffe for every class it loads."""
        if not any(str(d.value).split(".")[-1] == DECORATOR for d in cls.decorators):
            return
        runtime = griffe.dynamic_import(cls.path)
        doc = inspect.getdoc(runtime)
        if doc and cls.docstring is not None:
            cls.docstring.value = doc
