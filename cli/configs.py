"""``dronesearch configs``: the built-in configs, sweeps and studies, and where they are.

Thin: the listing and the name resolution are ``experiment.builtin``'s.
"""

from __future__ import annotations

import argparse

from dronesearch.experiment.builtin import CONFIGS_DIR, builtin_configs, require_builtin
from dronesearch.experiment.errors import UserError

EPILOG = """\
A built-in name is a file's path relative to the packaged configs folder, .yaml optional
(a leading configs/ too). Every command that takes a config, sweep or study file takes a
name instead; a file of that name in the working folder wins over it:
  dronesearch train fast
  dronesearch train smoke --set train.n_worlds=8
  dronesearch eval --config paper
  dronesearch sweep sweeps/FOLDER/NAME --dry-run    (the sweeps are listed below)
  dronesearch demo --config smoke

To change one, copy it and edit the copy; --path prints the file's absolute path:
  cp "$(dronesearch configs --path fast)" my_fast.yaml
  dronesearch train my_fast.yaml
A file's base: is relative to that file: in a copy of a file with a base, write the base's
absolute path (dronesearch configs --path NAME) or copy the base beside it.
"""


def build_parser(prog: str) -> argparse.ArgumentParser:
    """Arguments of ``dronesearch configs``."""
    parser = argparse.ArgumentParser(
        prog=prog,
        description="List the built-in configs, sweeps and studies (a one-line description "
        "each, grouped by folder), or print where one is.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "--path",
        metavar="NAME",
        help="print the absolute path of this built-in file (to copy and edit it), and exit",
    )
    return parser


def main(argv: list[str], prog: str = "dronesearch configs") -> int:
    """Run the command; returns the exit status."""
    args = build_parser(prog).parse_args(argv)
    if args.path is not None:
        # A name only: a file of the working folder is not what --path is asked about.
        print(require_builtin(args.path, f"--path {args.path!r} is not").resolve())
        return 0
    entries = builtin_configs()
    if not entries:
        raise UserError(f"no built-in configs found in {CONFIGS_DIR} (a broken install?)")
    print(f"built-in configs, sweeps and studies in {CONFIGS_DIR}")
    print("a name goes wherever a config, sweep or study file does (train, eval --config, ...)")
    width = max(len(e.name) for e in entries)
    folder = None
    for entry in entries:
        if entry.folder != folder:
            folder = entry.folder
            print(f"\n{folder or '.'}/")
        print(f"  {entry.name:<{width}}  {entry.kind:<6}  {entry.description}")
    return 0
