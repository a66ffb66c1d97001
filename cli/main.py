"""``dronesearch`` command: dispatches subcommands to the thin CLIs beside this module.

Each subcommand is a module of this package with a ``main(argv, prog) -> int``, imported
only when it runs (``dronesearch --help`` does not load torch or matplotlib). A
``UserError`` (bad config, path, flag) becomes a one-paragraph message on stderr and exit
status 2, never a traceback; a command stopped by a signal exits 128 + its number (130 for
Ctrl-C, 143 for SIGTERM, 129 for SIGHUP).
"""

from __future__ import annotations

import importlib
import os
import sys
from collections.abc import Callable, Sequence
from typing import NamedTuple

from dronesearch import __version__
from dronesearch.experiment.errors import UserError, signal_of, stop_status


class Command(NamedTuple):
    """A subcommand: the module ``dronesearch.cli.<module>`` that runs it, its one-line help."""

    module: str
    help: str

    @property
    def main(self) -> Callable[[list[str], str], int]:
        """The module's ``main(argv, prog)``, imported on first use."""
        main: Callable[[list[str], str], int] = importlib.import_module(
            f"dronesearch.cli.{self.module}"
        ).main
        return main


COMMANDS: dict[str, Command] = {
    "train": Command("train", "train a team from a YAML config (or --resume a run)"),
    "eval": Command("eval", "evaluate a run's learned team against the baselines"),
    "render": Command("render", "write a video of one episode of a policy"),
    "plot": Command("plot", "plot training curves of one or more runs"),
    "sweep": Command("sweep", "run a grid of train+eval trials (local pool or Ray)"),
    "tune": Command("tune", "hyperparameter search with Optuna"),
    "bench": Command("bench", "print throughput benchmarks of the simulator and trainer"),
    "demo": Command("demo", "the README's main job: a short end-to-end demonstration"),
    "configs": Command("configs", "list the built-in configs, sweeps and studies (names to use)"),
}


def usage() -> str:
    """Top-level help text."""
    width = max(map(len, COMMANDS))
    rows = "\n".join(f"  {name:<{width}}  {cmd.help}" for name, cmd in COMMANDS.items())
    return (
        f"dronesearch {__version__}: decentralized multi-agent RL for multi-target search\n\n"
        f"usage: dronesearch COMMAND [ARGS...]\n\ncommands:\n{rows}\n\n"
        "Run `dronesearch COMMAND --help` for the arguments of a command."
    )


def run_command(name: str, argv: Sequence[str]) -> int:
    """Run the subcommand ``name`` on ``argv``, mapping user errors to exit status 2."""
    prog = f"dronesearch {name}"
    try:
        return int(COMMANDS[name].main(list(argv), prog) or 0)
    except UserError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:  # Ctrl-C, or a stop signal a command turned into one
        print(f"{prog}: interrupted", file=sys.stderr)
        return stop_status(signal_of(exc))  # 128 + the signal: 130, 143 (SIGTERM), 129
    except BrokenPipeError:  # `| head`: main() ends it quietly
        raise
    except OSError as exc:  # a full disk, a read-only file system, a vanished folder
        where = f": {exc.filename}" if exc.filename else ""
        print(f"{prog}: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return 1


def _quiet_broken_pipe() -> int:
    """The reader of our output went away (``| head``): no traceback, as in shell tools."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())  # Python flushes stdout again at exit
    return 141  # 128 + SIGPIPE


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``dronesearch`` console script."""
    try:
        return _dispatch(list(sys.argv[1:] if argv is None else argv))
    except BrokenPipeError:
        return _quiet_broken_pipe()


def _dispatch(args: list[str]) -> int:
    """Print the help or the version, or run one command."""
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
    return run_command(name, args[1:])
