"""``dronesearch plot``: training curves of one or more runs (the paper's Fig. 5).

Reads ``RUN/metrics.jsonl`` (one JSON object per finished training episode, with
``team_return``) of every run, draws each run's smoothed team return per episode, the mean
over runs with a +/- std band, and the maximum possible return (all targets found without
a crash: ``WorldConfig.max_team_return``, 2700 - 0.3 n for the paper's team).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from dronesearch.cli.args import output_file, positive_int
from dronesearch.eval.plots import plot_training
from dronesearch.experiment import rundir
from dronesearch.experiment.errors import UserError


def read_returns(run_dir: Path) -> np.ndarray:
    """Team return of every finished training episode of a run, in order."""
    if not (run_dir / rundir.METRICS).is_file():
        raise UserError(
            f"{run_dir}: no {rundir.METRICS} (is it a run folder of dronesearch train?)"
        )
    try:
        returns = [float(row["team_return"]) for row in rundir.read_metrics(run_dir)]
    except (KeyError, TypeError, ValueError):
        raise UserError(f"{run_dir / rundir.METRICS}: a line without a team_return") from None
    if not returns:
        raise UserError(f"{run_dir / rundir.METRICS}: no finished training episodes yet")
    return np.array(returns)


def build_parser(prog: str) -> argparse.ArgumentParser:
    """The argument parser of ``dronesearch plot``."""
    p = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0] if __doc__ else "")
    p.add_argument("run_dirs", nargs="+", type=Path, metavar="RUN_DIR", help="run folders")
    p.add_argument(
        "--out", type=output_file, help="PNG file (default: RUN_DIR/training.png of the first run)"
    )
    p.add_argument(
        "--window",
        type=positive_int,
        default=10,
        help="moving-average window in episodes (default 10; 1 = raw)",
    )
    p.add_argument("--title", default="", help="figure title")
    return p


def main(argv: list[str], prog: str = "dronesearch plot") -> int:
    """Run ``dronesearch plot``; returns the exit status."""
    args = build_parser(prog).parse_args(argv)
    curves, labels, bounds = [], [], set()
    for run in args.run_dirs:
        cfg = rundir.read_config(run)
        curves.append(read_returns(run))
        labels.append(run.name)
        w = cfg.world
        bounds.add((w.max_team_return(w.max_steps), w.max_team_return(0)))
    max_return = bounds.pop() if len(bounds) == 1 else None  # runs of different worlds: no line
    out = args.out or args.run_dirs[0] / "training.png"
    if out.suffix.lower() != ".png":
        raise UserError(f"--out must be a .png file, got {str(out)!r}")
    out.parent.mkdir(parents=True, exist_ok=True)
    plot_training(curves, labels, out, max_return=max_return, window=args.window, title=args.title)
    n = ", ".join(str(c.size) for c in curves)
    print(f"{len(curves)} run(s), episodes {n} -> {out}")
    return 0
