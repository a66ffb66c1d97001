"""What a study leaves in its folder after every trial and at the end.

* ``best.yaml``: the best complete trial's full resolved experiment config (first seed),
  with its value and parameters in a comment header; ``dronesearch train best.yaml`` trains it.
* ``trials.csv``: ``study.trials_dataframe()`` (one row per trial: number, value, state,
  params as Optuna stores them, user attributes but the bulky ``config``, ``params`` and
  ``traceback``, durations). A pruned trial's value is its last intermediate value.
* ``summary.json``: counts per state, the best trial's number, value and decoded parameters,
  notes on what was skipped.
* ``history.png`` (``optuna.visualization.matplotlib.plot_optimization_history``) and
  ``importances.png`` (``plot_param_importances`` with the PED-ANOVA evaluator, which needs
  no scikit-learn; skipped with a note below 2 complete trials).

Every file is written to a temporary name and renamed, so a reader (or a second worker
writing at the same time) never sees half of one.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import optuna
import yaml
from optuna.trial import TrialState

from dronesearch.experiment import records

BEST_YAML = "best.yaml"
TRIALS_CSV = "trials.csv"
SUMMARY_JSON = "summary.json"
HISTORY_PNG = "history.png"
IMPORTANCES_PNG = "importances.png"
STATES = ("COMPLETE", "PRUNED", "FAIL", "RUNNING", "WAITING")


def counts(study: optuna.Study) -> dict[str, int]:
    """Trials per state name (COMPLETE, PRUNED, FAIL, RUNNING, WAITING)."""
    out = dict.fromkeys(STATES, 0)
    for trial in study.get_trials(deepcopy=False):
        out[trial.state.name] = out.get(trial.state.name, 0) + 1
    return out


def best_trial(study: optuna.Study) -> optuna.trial.FrozenTrial | None:
    """The best complete trial, or None when none is complete."""
    complete = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    if not complete:
        return None
    return study.best_trial


def write_report(study: optuna.Study, study_dir: Path, plots: bool = True) -> dict[str, Any]:
    """Write every file of the module docstring; returns the summary."""
    notes: list[str] = []
    best = best_trial(study)
    if best is not None:
        _atomic(study_dir / BEST_YAML, lambda p: p.write_text(best_yaml(study, best)))
    else:
        notes.append("no complete trial yet: no best.yaml")
    trials = study.get_trials(deepcopy=False)
    if trials:
        frame = study.trials_dataframe()
        bulky = [f"user_attrs_{k}" for k in ("config", "params", "traceback")]
        frame = frame.drop(columns=[c for c in bulky if c in frame.columns])
        _atomic(study_dir / TRIALS_CSV, lambda p: frame.to_csv(p, index=False))
    if plots:
        notes += write_plots(study, study_dir)
    summary = {
        "study": study.study_name,
        "counts": counts(study),
        "best": None
        if best is None
        else {
            "number": best.number,
            "value": best.value,
            "params": best.user_attrs.get("params", best.params),
        },
        "notes": notes,
    }
    records.write_json(study_dir / SUMMARY_JSON, summary)
    return summary


def best_yaml(study: optuna.Study, best: optuna.trial.FrozenTrial) -> str:
    """``best.yaml``: a comment header, then the trial's resolved config."""
    params = best.user_attrs.get("params", best.params)
    header = [
        f"# Best trial of study {study.study_name}: trial {best.number}, objective "
        f"{best.value:.3f} (mean team return of the learned team over the study's seeds).",
        "# Train it with: dronesearch train best.yaml",
        "# Sampled values:",
        *(f"#   {key}: {value}" for key, value in params.items()),
    ]
    config = best.user_attrs.get("config") or {}
    return "\n".join(header) + "\n" + yaml.safe_dump(config, sort_keys=False)


def write_plots(study: optuna.Study, study_dir: Path) -> list[str]:
    """``history.png`` and ``importances.png``; returns notes on what was skipped."""
    import matplotlib

    matplotlib.use("Agg")  # no display: the plots are files
    from optuna.visualization import matplotlib as vis

    notes: list[str] = []
    complete = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    if not complete:
        return ["no complete trial yet: no history.png"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # optuna's matplotlib plots are "experimental"
        ax = vis.plot_optimization_history(study, target_name="team return")
        _save(ax, study_dir / HISTORY_PNG)
        if len(complete) < 2:
            notes.append("fewer than 2 complete trials: no importances.png")
            return notes
        try:
            evaluator = optuna.importance.PedAnovaImportanceEvaluator()
            ax = vis.plot_param_importances(study, evaluator=evaluator)
        except (ValueError, RuntimeError, ZeroDivisionError) as exc:
            notes.append(f"no importances.png: {exc}")
            return notes
        _save(ax, study_dir / IMPORTANCES_PNG)
    return notes


def _save(ax: Any, path: Path) -> None:
    """Save the figure of Optuna's plot ``ax`` as a PNG at ``path`` and close it."""
    import matplotlib.pyplot as plt

    fig = ax.figure
    _atomic(path, lambda p: fig.savefig(p, dpi=100, bbox_inches="tight"))
    plt.close(fig)


def _atomic(path: Path, write: Callable[[Path], Any]) -> None:
    """Call ``write`` on a temporary name beside ``path``, then rename it to ``path``."""
    tmp = path.with_name(f".tmp-{os.getpid()}-{path.name}")
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
