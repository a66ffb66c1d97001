"""The built-in configs: the repository's ``configs/`` folder, shipped inside the package.

Every command that takes a config, sweep or study file (``train CONFIG``, ``eval --config``,
``render --config``, ``sweep SWEEP``, ``tune STUDY``, ``demo --config``) passes it through
``resolve_config``, so it also accepts a *name*: a path relative to the packaged folder,
``.yaml`` optional (``fast``, ``ablations/no_frontier``, ``sweeps/paper/fig7_team_size``,
whatever the folder holds). A leading
``configs/`` is accepted too, so the repository's own command lines
(``dronesearch train configs/smoke.yaml``) work from any folder once the package is
installed. An existing file always wins over a name. The files keep their ``base:`` paths
relative to themselves, so a packaged sweep's ``base: ../../fast.yaml`` resolves inside the
package as it does in a clone.

``builtin_configs`` lists them with a one-line description each (``dronesearch configs``).
Nothing here knows a particular file name: the folder's layout is whatever it holds.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

import yaml

from dronesearch.experiment.errors import UserError

CONFIGS_DIR = Path(__file__).resolve().parents[1] / "configs"
"""The packaged configs folder (``dronesearch/configs``; in a clone, the repository's)."""

SUFFIX = ".yaml"
PREFIX = "configs/"
"""A name may start with this, as the repository's command lines write their paths."""

SWEEP_KEYS = frozenset({"grid", "overrides", "seeds"})
"""Top-level keys of a sweep file that no experiment config has (a config has one ``seed``)."""

LISTING = "`dronesearch configs` lists the built-in configs, sweeps and studies"


@dataclass(frozen=True)
class BuiltinConfig:
    """One packaged file: its name, what it is, its folder and a one-line description."""

    name: str
    """Path relative to the configs folder, without ``.yaml`` (``ablations/no_frontier``)."""
    kind: str
    """``config``, ``sweep`` (a ``grid``, ``overrides`` or ``seeds``) or ``study`` (a ``space``)."""
    path: Path
    description: str

    @property
    def folder(self) -> str:
        """The folder the file is in, relative to the configs folder (``""`` at the top)."""
        parent = PurePosixPath(self.name).parent.as_posix()
        return "" if parent == "." else parent


def builtin_names(root: Path = CONFIGS_DIR) -> list[str]:
    """Every packaged file's name, sorted (top-level files first, then folder by folder)."""
    if not root.is_dir():
        return []
    names = [p.relative_to(root).with_suffix("").as_posix() for p in root.rglob(f"*{SUFFIX}")]
    return sorted(names, key=lambda n: (n.count("/") > 0, PurePosixPath(n).parent.as_posix(), n))


def builtin_path(name: str, root: Path = CONFIGS_DIR) -> Path | None:
    """The packaged file that ``name`` names, or None (a name never leaves the folder)."""
    text = name.strip().replace("\\", "/")
    if text.startswith(PREFIX):
        text = text[len(PREFIX) :]
    parts = PurePosixPath(text).parts
    if not parts or text.startswith("/") or ".." in parts:
        return None
    if not text.endswith(SUFFIX):
        text += SUFFIX
    path = root / text
    return path if path.is_file() else None


def resolve_config(given: str | Path, kind: str = "config", root: Path = CONFIGS_DIR) -> Path:
    """The file that a command's config argument means: an existing file, else a built-in name.

    ``kind`` (config, sweep, study) words the error: an unknown name raises a one-line
    ``UserError`` (exit status 2) naming it, with a did-you-mean among the built-in names
    when one is close, and where to find the list.
    """
    path = Path(given)
    if path.is_file():
        return path
    if path.is_dir():
        raise UserError(f"{given} is a folder; give a {kind} file or a built-in name ({LISTING})")
    return require_builtin(str(given), f"{kind} file not found: {given}, nor is it", root)


def require_builtin(name: str, lead: str = "not", root: Path = CONFIGS_DIR) -> Path:
    """The packaged file ``name`` names; else a one-line ``UserError`` with a did-you-mean.

    ``lead`` starts the message (``"<lead> a built-in name; did you mean ...? ..."``).
    """
    found = builtin_path(name, root)
    if found is not None:
        return found
    guess = suggestions(name, builtin_names(root))
    hint = f"did you mean {' or '.join(map(repr, guess))}? " if guess else ""
    raise UserError(f"{lead} a built-in name; {hint}{LISTING}")


def suggestions(given: str, names: list[str], n: int = 3) -> list[str]:
    """Built-in names close to ``given``: by the whole name, or by the file name alone."""
    text = given.strip().replace("\\", "/").removeprefix(PREFIX).removesuffix(SUFFIX)
    close = difflib.get_close_matches(text, names, n=n, cutoff=0.6)
    stems = {PurePosixPath(name).name: name for name in reversed(names)}
    for stem in difflib.get_close_matches(PurePosixPath(text).name, list(stems), n=n, cutoff=0.75):
        if stems[stem] not in close:
            close.append(stems[stem])
    return close[:n]


def builtin_configs(root: Path = CONFIGS_DIR) -> list[BuiltinConfig]:
    """Every packaged file with its kind and description, in ``builtin_names`` order."""
    out = []
    for name in builtin_names(root):
        path = root / f"{name}{SUFFIX}"
        kind, description = describe(path)
        out.append(BuiltinConfig(name, kind, path.resolve(), description))
    return out


def describe(path: Path) -> tuple[str, str]:
    """A file's kind and one-line description: its ``description:``, else its first comment.

    A file that does not read as YAML is still listed (as a config), with what is wrong.
    """
    try:
        text = path.read_text(encoding="utf-8")
        data = yaml.safe_load(text)
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        return "config", f"(unreadable: {type(exc).__name__})"
    data = data if isinstance(data, dict) else {}
    kind = "study" if "space" in data else "sweep" if SWEEP_KEYS & set(data) else "config"
    described = data.get("description")
    if isinstance(described, str) and described.strip():
        return kind, " ".join(described.split())
    for line in text.splitlines():
        if line.startswith("#") and line.strip("# \t"):
            return kind, line.lstrip("#").strip()
    return kind, ""
