"""``dronesearch`` command: dispatches subcommands to the thin CLIs of each layer.

Each subcommand lives in its own module with a ``main(argv) -> int``; they are imported only
when called, so ``dronesearch --help`` is instant. A ``UserError`` (bad config, path, flag)
becomes a one-paragraph message on stderr and exit status 2, never a traceback.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Sequence

from dronesearch import __version__
from dronesearch.errors import UserError

COMMANDS: dict[str, tuple[str, str]] = {
    "train": ("train.cli", "train a team from a YAML config (or --resume a run)"),
    "eval": ("eval.cli", "evaluate a run's learned team against the baselines"),
    "render": ("eval.render_cli", "write a video of one episode of a policy"),
    "plot": ("eval.plot_cli", "plot training curves of one or more runs"),
    "sweep": ("train.sweep_cli", "run a grid of train+eval trials (local pool or Ray)"),
    "bench": ("dronesearch.bench", "print throughput benchmarks of the simulator and trainer"),
    "demo": ("dronesearch.demo", "the README's main job: a short end-to-end demonstration"),
}


def usage() -> str:
    """Top-level help text."""
    width = max(map(len, COMMANDS))
    rows = "\n".join(f"  {name:<{width}}  {help_}" for name, (_, help_) in COMMANDS.items())
    return (
        f"dronesearch {__version__}: decentralized multi-agent RL for multi-target search\n\n"
        f"usage: dronesearch COMMAND [ARGS...]\n\ncommands:\n{rows}\n\n"
        "Run `dronesearch COMMAND --help` for the arguments of a command."
    )


def run_command(module_name: str, argv: Sequence[str], prog: str) -> int:
    """Import a command module and run its ``main``, mapping user errors to exit status 2."""
    try:
        module = importlib.import_module(module_name)
        return int(module.main(list(argv), prog=prog) or 0)
    except UserError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``dronesearch`` console script."""
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] in ("-h", "--help"):
        print(usage())
        return 0
    if args[0] == "--version":
        print(__version__)
        return 0
    name = args[0]
    if name not in COMMANDS:
        print(f"dronesearch: error: unknown command {name!r}\n\n{usage()}", file=sys.stderr)
        return 2
    return run_command(COMMANDS[name][0], args[1:], prog=f"dronesearch {name}")


if __name__ == "__main__":
    sys.exit(main())
