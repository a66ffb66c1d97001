"""mkdocs hook: write the generated reference pages before every build.

``docs/reference/config.md`` (``config_reference``) and ``docs/reference/cli.md``
(``cli_reference``) are rewritten, when they changed, before mkdocs reads ``docs/``, so that
``mkdocs build`` and ``mkdocs serve`` always show the current models and parsers; one
process imports the package once for both. The pages are committed too, and
``tests/test_docs_reference.py`` fails when a committed one is stale.

mkdocs.yml loads it: ``hooks: [scripts/docs_hooks.py]``.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from mkdocs.exceptions import PluginError

sys.path.insert(0, str(Path(__file__).resolve().parent))

import cli_reference  # a sibling script, found through the line above
import config_reference


def on_pre_build(config: Any, **kwargs: Any) -> None:
    """Write both pages; a field without a docstring stops the build with its name."""
    try:
        config_reference.write(config_reference.render())
        cli_reference.write(cli_reference.render())
    except config_reference.UndocumentedFieldError as exc:
        raise PluginError(f"config reference: {exc}") from None
