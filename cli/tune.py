"""``dronesearch tune STUDY.yaml``: hyperparameter search with Optuna (as RL Zoo does for SB3).

Thin: parsing only; the work is ``sweeps.tune.run_study``. Exit status 0 when the study has
its trials, 1 when none of them completed, 2 for a bad study file or flag (nothing ran),
128 + the signal's number when a signal stops it: 130 on Ctrl-C, 143 on SIGTERM, 129 on
SIGHUP (rerun the same command to go on).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from dronesearch.cli.args import add_backend_args, bounded_int
from dronesearch.experiment.builtin import resolve_config
from dronesearch.experiment.errors import signal_of, stop_status
from dronesearch.sweeps.backends import default_workers
from dronesearch.sweeps.study_spec import CategoricalDist, FloatDist, IntDist, Study, load_study

EPILOG = """\
A study file names a base config, fixed overrides, a search space (key path ->
float/int/categorical distribution), the number of trials, seeds, the objective's episodes,
pruning and the sampler; see configs/studies/. The study folder OUT/<name>/ holds study.db
(Optuna's SQLite storage), best.yaml (the best trial's config: dronesearch train best.yaml),
trials.csv, summary.json, history.png, importances.png and trials/<number>__seed<s>/ run
folders. Rerunning the same command resumes the study; a larger --trials extends it. With
--backend ray the study folder must be on a filesystem every node shares.
"""


def build_parser(prog: str) -> argparse.ArgumentParser:
    """Arguments of ``dronesearch tune``."""
    parser = argparse.ArgumentParser(
        prog=prog,
        description="Search hyperparameters with Optuna: each trial trains and scores a team.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "study", type=Path, help="study file (YAML), or a built-in name (dronesearch configs)"
    )
    add_backend_args(parser, "trials")
    parser.add_argument(
        "--trials",
        type=bounded_int(1, 100_000),
        default=None,
        help="complete or pruned trials to reach (default: the study file's trials; larger "
        "than before continues a finished study)",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=Path("runs/studies"),
        help="parent of the study folder (default: runs/studies/)",
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument(
        "--dry-run",
        action="store_true",
        help="validate the study file, list its space and the state of its storage, run nothing",
    )
    return parser


def main(argv: list[str], prog: str = "dronesearch tune") -> int:
    """Run the command; returns the exit status."""
    args = build_parser(prog).parse_args(argv)
    # A file or a built-in name; a ConfigError (exit 2) before anything runs.
    study = load_study(resolve_config(args.study, "study"))
    if args.dry_run:
        print_plan(study, args.out, args.trials)
        return 0
    from dronesearch.sweeps.tune import run_study

    workers = args.workers if args.workers is not None else default_workers()
    try:
        outcome = run_study(
            study, args.out, workers=workers, trials=args.trials, backend=args.backend,
            address=args.address, progress=not args.no_progress,
        )  # fmt: skip
    except KeyboardInterrupt as exc:
        print(
            f"{prog}: interrupted; the interrupted trials are queued again. "
            "Rerun the same command to resume.",
            file=sys.stderr,
        )
        return stop_status(signal_of(exc))
    return 0 if outcome.best_value is not None else 1


def describe(dist: FloatDist | IntDist | CategoricalDist) -> str:
    """One distribution as a short text."""
    if isinstance(dist, CategoricalDist):
        return f"one of {dist.choices}"
    scale = "log-uniform" if dist.log else "uniform"
    step = f", step {dist.step}" if dist.step not in (None, 1) else ""
    return f"{dist.type} {scale} in [{dist.low}, {dist.high}]{step}"


def print_plan(study: Study, out: Path, trials: int | None) -> None:
    """Print the space, the fixed settings and what the storage holds already."""
    from dronesearch.sweeps.tune_storage import stored_counts

    spec = study.spec
    study_dir = out / spec.name
    print(f"study {spec.name} -> {study_dir} (study file valid)")
    if spec.description:
        print(f"  {spec.description.strip()}")
    print(f"  base: {spec.base or '(defaults)'}")
    for key, value in spec.overrides.items():
        print(f"  override {key}: {value}")
    width = max(map(len, spec.space))
    for key, dist in spec.space.items():
        print(f"  space {key:<{width}}  {describe(dist)}")
    print(f"  trials: {spec.trials if trials is None else trials}, seeds: {spec.seeds}")
    print(f"  objective: {spec.objective.model_dump()}")
    print(f"  pruning: {spec.pruning.model_dump() if spec.prunes and spec.pruning else 'off'}")
    print(f"  sampler: {spec.sampler.model_dump()}")
    stored = stored_counts(study_dir, spec.name)
    if stored is None:
        print("  storage: none yet (a new study)")
    else:
        print("  storage: " + ", ".join(f"{n} {s.lower()}" for s, n in stored.items() if n))
