"""``dronesearch sweep SWEEP.yaml``: run a grid of train+eval trials, locally or on Ray.

Exit status: 0 when every trial is ok, 1 when some failed (they are in the summary with
their errors; rerun to retry them), 2 for a bad sweep file or flag (nothing ran), 128 + the
signal's number when a signal stops it (130 SIGINT, 143 SIGTERM, 129 SIGHUP).
"""

from __future__ import annotations

import argparse
import fnmatch
import sys
from collections.abc import Callable
from pathlib import Path

from dronesearch.cli.args import add_backend_args, bounded_float
from dronesearch.experiment.builtin import resolve_config
from dronesearch.experiment.errors import signal_of, stop_status
from dronesearch.sweeps.backends import make_backend
from dronesearch.sweeps.spec import Sweep, load_sweep
from dronesearch.sweeps.sweep import check_stale, stale_trials, tasks_for, trial_state

EPILOG = """\
A sweep file names a base config, a grid of key paths and values (cartesian product),
fixed overrides and seeds; see configs/sweeps/ and docs/SWEEPS.md. SWEEP is a file
or a built-in name (`dronesearch configs` lists them), e.g. sweeps/FOLDER/NAME. The sweep folder
OUT/<name>/ holds one folder per trial, summary.csv, summary.json and plots. Rerunning the
same command skips finished trials, retries failed ones and resumes interrupted ones.
Exit status: 0 all trials ok, 1 some failed, 2 bad sweep file or flag, 128 + N when
signal N stops it (130 Ctrl-C, 143 SIGTERM, 129 SIGHUP; rerun to resume).
"""


def build_parser(prog: str) -> argparse.ArgumentParser:
    """Arguments of ``dronesearch sweep``."""
    parser = argparse.ArgumentParser(
        prog=prog,
        description="Run a grid of train+evaluate trials over seeds (local processes or Ray).",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "sweep", type=Path, help="sweep file (YAML), or a built-in name (dronesearch configs)"
    )
    add_backend_args(parser, "trials")
    parser.add_argument(
        "--cpus-per-trial",
        type=bounded_float(0.01, 1024.0),
        default=1.0,
        help="CPUs each trial reserves, and its cap on BLAS/OpenMP threads and on its "
        "train.torch_threads (default: 1; the trial's config.yaml records the count it ran with)",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=Path("runs/sweeps"),
        help="parent of the sweep folder (default: runs/sweeps/)",
    )
    parser.add_argument(
        "--only",
        metavar="PATTERN",
        action="append",
        default=None,
        help="run only trials whose id matches this glob (repeatable), e.g. 'n_drones=3__*'",
    )
    parser.add_argument(
        "--dry-run",
        action="store_true",
        help="validate the sweep, list its trials and their state, run nothing",
    )
    return parser


def main(argv: list[str], prog: str = "dronesearch sweep") -> int:
    """Run the command; returns the exit status."""
    args = build_parser(prog).parse_args(argv)
    # A file or a built-in name; a ConfigError (exit 2) before anything runs.
    sweep = load_sweep(resolve_config(args.sweep, "sweep"))

    def only(trial_id: str) -> bool:
        return args.only is None or any(fnmatch.fnmatchcase(trial_id, p) for p in args.only)

    if args.dry_run:
        print_plan(sweep, args.out, only)
        return 0
    backend = make_backend(
        args.backend, workers=args.workers, address=args.address, cpus_per_trial=args.cpus_per_trial
    )
    from dronesearch.sweeps.sweep import run_sweep

    try:
        outcome = run_sweep(sweep, args.out, backend, only=only)
    except KeyboardInterrupt as exc:
        print(
            f"{prog}: interrupted; running trials saved checkpoints where they could. "
            "Rerun the same command to resume.",
            file=sys.stderr,
        )
        return stop_status(signal_of(exc))
    return 1 if outcome.failed else 0


def print_plan(sweep: Sweep, out: Path, only: Callable[[str], bool] | None = None) -> None:
    """Print every trial with its state (new, done, failed, resume) and the grid."""
    sweep_dir = out / sweep.spec.name
    tasks = [t for t in tasks_for(sweep, sweep_dir) if only is None or only(t.trial_id)]
    stale = stale_trials(tasks)
    states = ["stale" if t.trial_id in stale else trial_state(t) for t in tasks]
    width = max((len(t.trial_id) for t in tasks), default=8)
    print(f"sweep {sweep.spec.name} -> {sweep_dir}: {len(tasks)} trials (all configs valid)")
    if sweep.spec.description:
        print(f"  {sweep.spec.description.strip()}")
    for key, values in sweep.spec.grid.items():
        print(f"  grid {key}: {values}")
    for key, value in sweep.spec.overrides.items():
        print(f"  override {key}: {value}")
    print(f"  seeds: {sweep.spec.seeds}")
    for task, state in zip(tasks, states, strict=True):
        print(f"  {task.trial_id:<{width}}  {state}")
    counts = {s: states.count(s) for s in ("new", "resume", "failed", "done")}
    print("  " + ", ".join(f"{n} {s}" for s, n in counts.items()))
    check_stale(tasks, stale)  # a run would refuse these: so does the dry run, naming them
