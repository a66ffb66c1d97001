"""``dronesearch train``: train a team from a YAML config, or resume a run.

    dronesearch train CONFIG [--seed N] [--out DIR] [--set key.path=value ...] [--no-progress]
    dronesearch train CONFIG [--seed N] [--set key.path=value ...] --print-config
    dronesearch train --resume RUN_DIR [--no-progress]

Thin: parsing only; the work is ``train.run.train_run`` / ``resume_run``. Exit status 0 on
success, 2 on bad input (config, flags, run folder) or a diverged run, and 128 + the signal's
number when a signal stops it: 130 on Ctrl-C (SIGINT), 143 on SIGTERM, 129 on SIGHUP (after
saving a checkpoint and printing how to resume).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import yaml

from dronesearch.cli.args import seed_int
from dronesearch.experiment import rundir
from dronesearch.experiment.builtin import resolve_config
from dronesearch.experiment.config import add_set_argument, load_config
from dronesearch.experiment.errors import TrainingInterruptedError, UserError, stop_status
from dronesearch.train.run import resume_run, train_run
from dronesearch.train.summary import format_summary


def build_parser(prog: str) -> argparse.ArgumentParser:
    """Arguments of ``dronesearch train``."""
    p = argparse.ArgumentParser(
        prog=prog,
        description="Train one SB3 model per drone (DA2C) in lockstep, from a YAML config.",
        epilog="Example: dronesearch train smoke --set train.n_worlds=8 (a built-in name; "
        "or a YAML file)",
    )
    p.add_argument(
        "config",
        nargs="?",
        type=Path,
        help="experiment YAML, or a built-in name (fast, paper, smoke, ...: dronesearch configs)",
    )
    p.add_argument(
        "--resume", type=Path, metavar="RUN_DIR", help="continue this run from its last checkpoint"
    )
    p.add_argument("--seed", type=seed_int, help="run seed (same as --set seed=N)")
    p.add_argument("--out", type=Path, help="parent folder of the run folder (default: runs/)")
    add_set_argument(p)
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--print-config",
        action="store_true",
        help="print the resolved config (its base: chain, the defaults and --set applied) as "
        "YAML, and exit without training",
    )
    return p


def main(argv: list[str], prog: str = "dronesearch train") -> int:
    """Run the command; returns the exit status."""
    args = build_parser(prog).parse_args(argv)
    # train.run (torch, SB3) is imported only once the input checked out, so a bad config
    # or flag is reported at once.

    command = ["dronesearch", "train", *argv]
    try:
        if args.resume is not None:
            given = [
                name
                for name, value in (
                    ("CONFIG", args.config), ("--seed", args.seed), ("--out", args.out),
                    ("--set", args.overrides), ("--print-config", args.print_config),
                )
                if value
            ]  # fmt: skip
            if given:
                raise UserError(
                    "--resume continues a run with its own config; it takes no "
                    f"{', '.join(given)}. To train with another config, start a new run."
                )
            run_dir = resume_run(args.resume, progress=not args.no_progress, command=command)
        else:
            if args.config is None:
                raise UserError(
                    "give a CONFIG file or built-in name (e.g. smoke) or --resume RUN_DIR"
                )
            overrides = list(args.overrides) + (
                [f"seed={args.seed}"] if args.seed is not None else []
            )
            cfg = load_config(resolve_config(args.config), overrides)
            if args.print_config:
                shown = "".join(f" --set {o}" for o in args.overrides)
                shown += f" --seed {args.seed}" if args.seed is not None else ""
                print(f"# {args.config}, resolved{shown}")
                print(yaml.safe_dump(cfg.to_dict(), sort_keys=False), end="")
                return 0
            run_dir = train_run(
                cfg, args.out or Path("runs"), progress=not args.no_progress, command=command
            )
    except TrainingInterruptedError as exc:  # a plain Ctrl-C is the dispatcher's (cli.main)
        print(f"{prog}: {exc}", file=sys.stderr)
        return stop_status(exc.signum)
    summary = rundir.read_summary(run_dir) or {}
    print(format_summary(summary))
    return 0
