"""Bring a run folder to a finished training run: reuse it, resume it, or start it.

Sweeps and studies train their trials in folders they name themselves, and a killed command
leaves those folders in any state. ``complete_run`` is what both do with a trial's folder so
that an interrupted trial keeps what it had learned.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Literal

from dronesearch.experiment import rundir
from dronesearch.experiment.config import ExperimentConfig
from dronesearch.experiment.errors import UserError
from dronesearch.train.run import IterationHook, resume_run, train_run

Outcome = Literal["reused", "resumed", "trained"]


def complete_run(
    cfg: ExperimentConfig,
    run_dir: Path,
    *,
    command: list[str] | None = None,
    on_iteration: IterationHook | None = None,
) -> Outcome:
    """Make ``run_dir`` a completed training run of ``cfg``; returns what it took.

    * ``reused``: the folder holds a completed run already (only its evaluation may be
      missing);
    * ``resumed``: training went on from the folder's newest checkpoint, with its own config;
    * ``trained``: training started afresh (a folder killed before its first checkpoint is
      cleared first).

    A run that diverged raises ``RuntimeError``: training is deterministic, so resuming it
    would diverge at the same step; deleting the folder trains it again. A folder holding a
    run of another config (a leftover of another sweep or study) raises ``UserError``.
    """
    if rundir.is_run_dir(run_dir) and not _trains(run_dir, cfg):
        raise UserError(f"{run_dir} holds a run of another config; delete it or use another --out")
    status = rundir.run_status(run_dir)
    if status == "completed":
        return "reused"
    if status == "diverged":
        raise RuntimeError(
            f"training diverged in an earlier attempt (see {run_dir / 'summary.json'}); "
            "delete the trial folder to train it again"
        )
    if rundir.has_checkpoint(run_dir):
        resume_run(run_dir, progress=False, command=command, on_iteration=on_iteration)
        return "resumed"
    if run_dir.exists():  # started but killed before its first checkpoint
        shutil.rmtree(run_dir)
    train_run(cfg, run_dir=run_dir, progress=False, command=command, on_iteration=on_iteration)
    return "trained"


def adopt_run(old: Path, new: Path, cfg: ExperimentConfig) -> bool:
    """Move an interrupted attempt's run folder ``old`` to ``new`` if it trains ``cfg``.

    A study retries an interrupted trial under a new trial number, so its folder has a new
    name; adopting the old folder lets ``complete_run`` resume it instead of starting over.
    Nothing moves (False) when ``new`` exists already, ``old`` is not a run folder, or its
    config differs from ``cfg``.
    """
    if new.exists() or not rundir.is_run_dir(old):
        return False
    try:
        if not _trains(old, cfg):
            return False
    except UserError:  # an unreadable config: train afresh, keep the old folder as it is
        return False
    new.parent.mkdir(parents=True, exist_ok=True)
    old.rename(new)
    return True


def _trains(run_dir: Path, cfg: ExperimentConfig) -> bool:
    """Whether the run folder's resolved config is ``cfg`` (``UserError`` if unreadable)."""
    return rundir.read_config(run_dir).to_dict() == cfg.to_dict()
